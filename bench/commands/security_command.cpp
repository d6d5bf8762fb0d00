// `legbench security init DIR`: a lab's DDS Security files (bench/telemetry/security_identity.h), made
// with the openssl command: one lab CA (identity CA and permissions CA at once), an identity
// certificate and a private key per role, the governance and each role's permissions signed by the
// CA as S/MIME, as DDS Security's builtin plugins read them. What the documents say: docs/security.md.

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <random>
#include <regex>
#include <string>
#include <system_error>
#include <vector>

#include <fmt/format.h>

#include <legbench/bench/commands/child_process.h>
#include <legbench/bench/commands/command.h>
#include <legbench/bench/commands/stop_signals.h>
#include <legbench/bench/commands/temporary_directory.h>
#include <legbench/bench/telemetry/security_documents.h>
#include <legbench/bench/telemetry/security_identity.h>

namespace legbench::commands {

namespace {

namespace fs = std::filesystem;
using telemetry::SecurityError;

struct SecurityInitOptions {
  std::string dir;
  std::string bench = "lab";
  int days = 365;
  bool force = false;
};

// The permissions start a little before now: a lab machine whose clock is behind still takes them.
constexpr auto kClockSkewAllowance = std::chrono::hours(1);
// Cyclone's authentication takes RSA-2048 and EC P-256 keys; P-256 is the smaller and faster.
constexpr const char* kCurve = "ec_paramgen_curve:prime256v1";

// The openssl command, each run's stderr kept for the error that names what failed.
class Openssl {
 public:
  Openssl(StopSignals& signals, fs::path scratch) : signals_(signals), scratch_(std::move(scratch)) {}

  void run(std::vector<std::string> args, const std::string& what) {
    args.insert(args.begin(), "openssl");
    const fs::path out = scratch_ / "openssl.out";
    const fs::path err = scratch_ / "openssl.err";
    ChildProcess child(args, out, err);
    const ChildExit exit = child.wait(signals_, std::chrono::milliseconds(100), nullptr);
    if (exit.stop_signal != 0) throw SecurityError(what + ": stopped by " + signal_name(exit.stop_signal));
    if (exit.exit_code != 0) {
      std::ifstream in(err);
      std::string first_line;
      std::getline(in, first_line);
      throw SecurityError(fmt::format("{}: openssl {} failed (exit {}): {}", what, args[1], exit.exit_code, first_line));
    }
  }

  const fs::path& scratch() const { return scratch_; }

 private:
  StopSignals& signals_;
  fs::path scratch_;
};

void check_bench_name(const std::string& name) {
  // It goes into the certificates' subjects (OU=NAME) and the permissions: a plain word.
  static const std::regex kName("[A-Za-z0-9][A-Za-z0-9._-]{0,63}");
  if (!std::regex_match(name, kName)) {
    throw SecurityError("--bench \"" + name + "\": letters, digits, '.', '_' and '-' only (up to 64), e.g. --bench bench1");
  }
}

// DIR must be new or empty, unless --force (which overwrites the files made here, nothing else).
void check_target(const fs::path& dir, bool force) {
  std::error_code error;
  if (!fs::exists(dir, error)) return;
  if (!fs::is_directory(dir, error)) throw SecurityError(dir.string() + ": exists and is not a folder");
  if (!force && !fs::is_empty(dir, error)) {
    throw SecurityError(dir.string() + ": exists and is not empty; --force makes the lab's files anew there "
                        "(every participant then needs the new ones)");
  }
}

void make_folder(const fs::path& dir) {
  std::error_code error;
  fs::create_directories(dir, error);
  if (error) throw SecurityError(dir.string() + ": cannot be made: " + error.message());
}

// An empty file only its owner may read and write, for openssl to write a private key into: the key is
// never readable by others, not even for a moment (openssl keeps the mode of a file it truncates).
void make_private_file(const fs::path& file) {
  const int fd = ::open(file.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0600);
  if (fd < 0 || ::fchmod(fd, 0600) != 0) {
    if (fd >= 0) ::close(fd);
    throw SecurityError(file.string() + ": cannot be made with mode 0600: " + std::strerror(errno));
  }
  ::close(fd);
}

void write_text(const fs::path& file, const std::string& text) {
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out << text;
  if (!out.flush()) throw SecurityError(file.string() + ": cannot be written");
}

std::string random_serial() {
  std::random_device random;
  const std::uint64_t serial = (static_cast<std::uint64_t>(random()) << 31) ^ random();
  return fmt::format("0x{:016x}", serial | 1);  // never 0
}

void make_private_key(Openssl& openssl, const fs::path& key) {
  make_private_file(key);
  openssl.run({"genpkey", "-algorithm", "EC", "-pkeyopt", kCurve, "-out", key.string()}, key.string());
  fs::permissions(key, fs::perms::owner_read | fs::perms::owner_write);
}

// The lab CA: self-signed, allowed to sign certificates and (digitalSignature) the S/MIME documents.
void make_ca(Openssl& openssl, const fs::path& ca, const SecurityInitOptions& options) {
  make_folder(ca);
  make_private_key(openssl, ca / "key.pem");
  openssl.run({"req", "-x509", "-new", "-key", (ca / "key.pem").string(), "-out", (ca / "cert.pem").string(), "-days",
               std::to_string(options.days), "-set_serial", random_serial(), "-subj",
               "/O=legbench/OU=" + options.bench + "/CN=legbench " + options.bench + " CA", "-addext",
               "basicConstraints=critical,CA:TRUE", "-addext", "keyUsage=critical,digitalSignature,keyCertSign,cRLSign"},
              (ca / "cert.pem").string());
}

// "/O=legbench/OU=NAME/CN=ROLE" for openssl, "CN=ROLE,OU=NAME,O=legbench" (RFC 2253) for the permissions.
std::string openssl_subject(const std::string& bench, std::string_view role) {
  return "/O=legbench/OU=" + bench + "/CN=" + std::string(role);
}
std::string rfc2253_subject(const std::string& bench, std::string_view role) {
  return "CN=" + std::string(role) + ",OU=" + bench + ",O=legbench";
}

void make_identity(Openssl& openssl, const fs::path& ca, const fs::path& role_dir, std::string_view role,
                   const SecurityInitOptions& options) {
  make_folder(role_dir);
  make_private_key(openssl, role_dir / "key.pem");
  const fs::path request = openssl.scratch() / (std::string(role) + ".csr");
  openssl.run({"req", "-new", "-key", (role_dir / "key.pem").string(), "-subj", openssl_subject(options.bench, role),
               "-out", request.string()},
              request.string());
  openssl.run({"x509", "-req", "-in", request.string(), "-CA", (ca / "cert.pem").string(), "-CAkey",
               (ca / "key.pem").string(), "-set_serial", random_serial(), "-days", std::to_string(options.days), "-out",
               (role_dir / "cert.pem").string()},
              (role_dir / "cert.pem").string());
}

// Signed as DDS Security expects: S/MIME, clear text (the document readable in the file), by the CA.
void sign(Openssl& openssl, const fs::path& ca, const std::string& document, const fs::path& signed_file) {
  const fs::path text = openssl.scratch() / (signed_file.stem().string() + ".xml");
  write_text(text, document);
  openssl.run({"smime", "-sign", "-text", "-in", text.string(), "-out", signed_file.string(), "-signer",
               (ca / "cert.pem").string(), "-inkey", (ca / "key.pem").string()},
              signed_file.string());
}

int run_security_init(const SecurityInitOptions& options) {
  try {
    StopSignals signals;
    check_bench_name(options.bench);
    const fs::path dir(options.dir);
    check_target(dir, options.force);
    if (find_on_path("openssl").empty()) {
      throw SecurityError("the openssl command is not on PATH (Debian package openssl; ./legbench installs it)");
    }
    TemporaryDirectory scratch("legbench-security-");
    Openssl openssl(signals, scratch.path());
    make_folder(dir);
    const fs::path ca = dir / "ca";
    make_ca(openssl, ca, options);
    const auto now = std::chrono::system_clock::now();
    const auto not_before = now - kClockSkewAllowance;
    const auto not_after = now + std::chrono::days(options.days);
    sign(openssl, ca, telemetry::governance_xml(), dir / "governance.p7s");
    for (const std::string_view role : telemetry::kSecurityRoles) {
      const fs::path role_dir = dir / role;
      make_identity(openssl, ca, role_dir, role, options);
      sign(openssl, ca, telemetry::permissions_xml(role, rfc2253_subject(options.bench, role), not_before, not_after),
           role_dir / "permissions.p7s");
    }
    // Every role's files as a participant will load them: what was made is what works.
    for (const std::string_view role : telemetry::kSecurityRoles) telemetry::load_security_identity(dir, role);
    std::fprintf(stdout,
                 "made the DDS Security files of lab \"%s\" in %s, valid %d days:\n"
                 "  ca/cert.pem ca/key.pem          the lab CA (identity and permissions CA); keep ca/key.pem off the bench\n"
                 "  governance.p7s                  authenticated participants only; legbench/* encrypted\n"
                 "  service/ operator/ ci/ viewer/  cert.pem, key.pem (mode 0600), permissions.p7s\n"
                 "use: legbench run --security %s ...; legbench record --security %s ... (docs/security.md)\n",
                 options.bench.c_str(), dir.string().c_str(), options.days, dir.string().c_str(), dir.string().c_str());
    return kExitOk;
  } catch (const std::exception& error) {
    std::fprintf(stderr, "legbench security init: %s\n", error.what());
    return kExitBadInput;
  }
}

}  // namespace

void register_security_command(CLI::App& app, CommandContext& context) {
  CLI::App* security = app.add_subcommand(
      "security", "DDS Security for a lab: who may move the leg, who may only watch (docs/security.md).");
  security->require_subcommand(1);
  auto options = std::make_shared<SecurityInitOptions>();
  CLI::App* init = security->add_subcommand(
      "init", "Make a lab's DDS Security files with openssl: a lab CA, an identity certificate and key per role "
              "(service, operator, ci, viewer), and the governance and permissions signed by the CA.");
  init->add_option("DIR", options->dir, "The folder to make (new or empty, unless --force)")->required()->type_name("DIR");
  init->add_option("--bench", options->bench, "The lab's or bench's name, in every certificate's subject (OU=NAME)")
      ->capture_default_str()
      ->type_name("NAME");
  init->add_option("--days", options->days, "How long the certificates and permissions are valid, days")
      ->check(CLI::Range(1, 36500))
      ->capture_default_str()
      ->type_name("N");
  init->add_flag("--force", options->force, "Write into a DIR that is not empty (overwrites the files it makes)");
  init->footer(
      "Examples:\n"
      "  legbench security init /etc/legbench/security --bench bench1\n"
      "      the lab's files; then `legbench run --security /etc/legbench/security ...` on the bench\n"
      "  legbench security init lab-security --days 30 --force\n"
      "      new files for a month, over the old ones (every participant needs the new ones)\n"
      "\n"
      "Makes DIR/ca/{cert.pem,key.pem} (one CA for identities and permissions), DIR/governance.p7s, and per\n"
      "role DIR/ROLE/{cert.pem,key.pem,permissions.p7s}; private keys are mode 0600. A participant needs\n"
      "ca/cert.pem, governance.p7s and its role's folder: copy those, and keep ca/key.pem off the benches.\n"
      "service publishes every legbench topic but legbench/RunRequest and legbench/RunCancel, and subscribes\n"
      "those two; operator and ci publish those two and subscribe everything; viewer only subscribes, and\n"
      "not to those two. Needs the openssl command.\n"
      "Exit status: 0 made; 2 bad arguments, DIR not empty without --force, or openssl failed.");
  init->callback([options, &context] { context.exit_code = run_security_init(*options); });
}

}  // namespace legbench::commands
