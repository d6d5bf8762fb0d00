// load_security_identity: see security_identity.h.

#include <legbench/bench/telemetry/security_identity.h>

#include <algorithm>
#include <fstream>
#include <system_error>

namespace legbench::telemetry {
namespace {

namespace fs = std::filesystem;

// Enough of a file's start to recognise its kind; a PEM key or certificate begins with its marker.
constexpr std::size_t kHeadBytes = 4096;

std::string head_of(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::string head(kHeadBytes, '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<std::size_t>(in.gcount()));
  return head;
}

const std::string kFix = "make the lab's files with `legbench security init DIR` (docs/security.md)";

// `file` exists, is a regular file, can be read, and its start holds `marker`.
void check_file(const fs::path& file, std::string_view marker, std::string_view kind) {
  std::error_code error;
  const fs::file_status status = fs::status(file, error);
  if (!fs::exists(status)) throw SecurityError(file.string() + ": missing (" + kFix + ")");
  if (!fs::is_regular_file(status)) throw SecurityError(file.string() + ": not a regular file");
  std::ifstream probe(file, std::ios::binary);
  if (!probe) throw SecurityError(file.string() + ": cannot be read (permission denied?)");
  const std::string head = head_of(file);
  if (head.find(marker) == std::string::npos) {
    throw SecurityError(file.string() + ": not " + std::string(kind) + " (no \"" + std::string(marker) +
                        "\"); " + kFix);
  }
}

}  // namespace

bool is_security_role(std::string_view role) {
  return std::find(kSecurityRoles.begin(), kSecurityRoles.end(), role) != kSecurityRoles.end();
}

SecurityIdentity load_security_identity(const fs::path& dir, std::string_view role) {
  if (!is_security_role(role)) {
    throw SecurityError("security role \"" + std::string(role) + "\": not one of service, operator, ci, viewer");
  }
  std::error_code error;
  if (!fs::is_directory(dir, error)) throw SecurityError(dir.string() + ": no such security folder (" + kFix + ")");
  const fs::path root = fs::absolute(dir, error);
  SecurityIdentity identity;
  identity.role = std::string(role);
  identity.identity_ca = root / "ca" / "cert.pem";
  identity.permissions_ca = identity.identity_ca;
  identity.governance = root / "governance.p7s";
  identity.identity_certificate = root / role / "cert.pem";
  identity.private_key = root / role / "key.pem";
  identity.permissions = root / role / "permissions.p7s";
  check_file(identity.identity_ca, "-----BEGIN CERTIFICATE-----", "a PEM certificate");
  check_file(identity.governance, "multipart/signed", "an S/MIME signed document");
  check_file(identity.identity_certificate, "-----BEGIN CERTIFICATE-----", "a PEM certificate");
  check_file(identity.private_key, "PRIVATE KEY-----", "a PEM private key");
  check_file(identity.permissions, "multipart/signed", "an S/MIME signed document");
  return identity;
}

}  // namespace legbench::telemetry
