// The dds.sec.* properties and the secured participant: see dds_security.h.

#include <legbench/bench/telemetry/dds_security.h>

#include <dlfcn.h>

#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <system_error>

#include <legbench/bench/telemetry/dds_entities.h>
#include <legbench/bench/telemetry/security_documents.h>

namespace legbench::telemetry {
namespace {

namespace fs = std::filesystem;
using QosPtr = std::unique_ptr<dds_qos_t, decltype(&dds_delete_qos)>;

struct Plugin {
  const char* kind;  // the property prefix: dds.sec.<kind>.library.*
  const char* library;
  const char* init;
  const char* finalize;
};

// Cyclone's built-in plugins and their entry points (Cyclone DDS, "DDS Security" configuration).
constexpr Plugin kPlugins[] = {
    {"auth", "dds_security_auth", "init_authentication", "finalize_authentication"},
    {"access", "dds_security_ac", "init_access_control", "finalize_access_control"},
    {"crypto", "dds_security_crypto", "init_crypto", "finalize_crypto"},
};

std::string file_uri(const fs::path& file) { return "file:" + file.string(); }

// A domain's identity in this process, by the folder and role it came from.
std::string identity_key(const SecurityIdentity& identity) {
  return identity.permissions.string() + " (" + identity.role + ")";
}

}  // namespace

fs::path security_plugin_directory() {
  Dl_info info{};
  if (::dladdr(reinterpret_cast<void*>(&dds_create_participant), &info) == 0 || info.dli_fname == nullptr) return {};
  const fs::path dir = fs::path(info.dli_fname).parent_path() / "libddsc0debian";
  std::error_code error;
  return fs::is_regular_file(dir / "libdds_security_auth.so", error) ? dir : fs::path();
}

void set_security_properties(dds_qos_t* qos, const SecurityIdentity& identity) {
  const fs::path plugins = security_plugin_directory();
  for (const Plugin& plugin : kPlugins) {
    const std::string prefix = std::string("dds.sec.") + plugin.kind + ".library.";
    const std::string path =
        plugins.empty() ? std::string(plugin.library) : (plugins / ("lib" + std::string(plugin.library) + ".so")).string();
    dds_qset_prop(qos, (prefix + "path").c_str(), path.c_str());
    dds_qset_prop(qos, (prefix + "init").c_str(), plugin.init);
    dds_qset_prop(qos, (prefix + "finalize").c_str(), plugin.finalize);
  }
  dds_qset_prop(qos, "dds.sec.auth.identity_ca", file_uri(identity.identity_ca).c_str());
  dds_qset_prop(qos, "dds.sec.auth.identity_certificate", file_uri(identity.identity_certificate).c_str());
  dds_qset_prop(qos, "dds.sec.auth.private_key", file_uri(identity.private_key).c_str());
  dds_qset_prop(qos, "dds.sec.access.permissions_ca", file_uri(identity.permissions_ca).c_str());
  dds_qset_prop(qos, "dds.sec.access.governance", file_uri(identity.governance).c_str());
  dds_qset_prop(qos, "dds.sec.access.permissions", file_uri(identity.permissions).c_str());
}

dds_entity_t make_participant(std::uint32_t domain, const std::optional<SecurityIdentity>& identity) {
  const std::string where = "dds_create_participant on domain " + std::to_string(domain);
  if (!identity) return check_entity(dds_create_participant(domain, nullptr, nullptr), where);

  if (domain > static_cast<std::uint32_t>(kLastDomainId)) {
    throw TelemetryError(where + ": DDS Security covers domains " + std::to_string(kFirstDomainId) + ".." +
                         std::to_string(kLastDomainId) + " only (Cyclone's access control reads no higher id)");
  }
  static std::mutex mutex;
  static std::map<std::uint32_t, std::string> identities;  // what each domain of this process uses
  const std::lock_guard lock(mutex);
  const std::string key = identity_key(*identity);
  // Cyclone drops a domain (and its plugins' permissions) with its last participant in the process.
  if (dds_lookup_participant(domain, nullptr, 0) <= 0) identities.erase(domain);
  if (const auto it = identities.find(domain); it != identities.end() && it->second != key) {
    throw TelemetryError(where + " as " + identity->role + ": this process is already " + it->second +
                         " on that domain, and Cyclone keeps one set of permissions per domain and process");
  }
  const QosPtr qos(dds_create_qos(), &dds_delete_qos);
  set_security_properties(qos.get(), *identity);
  const dds_entity_t participant = dds_create_participant(domain, qos.get(), nullptr);
  if (participant < 0) {
    throw TelemetryError(where + " as " + identity->role + " (security files " + identity->permissions.string() +
                         " and the lab's): " + dds_strretcode(participant) +
                         "; Cyclone's reason is logged above (a certificate or document not signed by the lab CA, "
                         "expired permissions, a domain the governance does not cover)");
  }
  identities.emplace(domain, key);
  return participant;
}

}  // namespace legbench::telemetry
