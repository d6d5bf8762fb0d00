#pragma once
// DDS Security on a Cyclone participant: the `dds.sec.*` properties that load Cyclone's built-in
// authentication, access-control and cryptography plugins and hand them one role's files
// (security_identity.h). What the governance and the permissions say is in docs/security.md.
//
//   const auto identity = load_security_identity("lab-security", "operator");   // SecurityError if unusable
//   DdsEntity participant(make_participant(domain, identity));                // TelemetryError if refused
//   ... topics, readers and writers as usual; access control is by topic name ("legbench/RunRequest")
//
// make_participant(domain, std::nullopt) is a plain participant, exactly as without security.
// A role that may not use a topic gets DDS_RETCODE_NOT_ALLOWED_BY_SECURITY from dds_create_topic (a
// viewer on legbench/RunRequest) or from dds_create_writer / dds_create_reader (the service writing
// legbench/RunRequest): that is the "not permitted" of a client (docs/security.md, "Roles").
// Cyclone's access control keeps one set of permissions per domain in a process (the first secured
// participant's), so make_participant refuses a second, different identity on a domain the process
// already uses: a process is one role (run one process per role, as serve/submit/status do).
// Cyclone reads CYCLONEDDS_URI for the domain's network config: call ensure_cyclone_config() first.

#include <dds/dds.h>

#include <cstdint>
#include <filesystem>
#include <optional>

#include <legbench/bench/telemetry/security_identity.h>

namespace legbench::telemetry {

// Where Debian's libddsc keeps its security plugins (libdds_security_{auth,ac,crypto}.so): the
// folder libddsc0debian beside the libddsc this process loaded; empty when it is not there, and the
// plugins are then loaded by name from the library path.
std::filesystem::path security_plugin_directory();

// Puts the plugins' library paths and the identity's files (as file: URIs) on a participant QoS.
void set_security_properties(dds_qos_t* qos, const SecurityIdentity& identity);

// A participant on `domain`: secured with `identity` when there is one, a plain one otherwise.
// TelemetryError naming the domain and the role when Cyclone refuses it (Cyclone logs its reason,
// e.g. a certificate not signed by the CA, to stderr), or when the process already has another
// identity on the domain. The caller owns it (DdsEntity, or dds_delete).
dds_entity_t make_participant(std::uint32_t domain, const std::optional<SecurityIdentity>& identity);

}  // namespace legbench::telemetry
