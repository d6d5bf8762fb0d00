#pragma once
// The DDS Security files of one role of a lab (docs/security.md): what `legbench security init DIR`
// makes, and what `--security DIR` on a command points Cyclone at. Plain files, no Cyclone here:
// dds_security.h puts them on a participant.
//
//   DIR/ca/cert.pem                the lab CA: identity CA and permissions CA (one CA for both)
//   DIR/governance.p7s             the domain's rules, signed by the CA (one for every role)
//   DIR/<role>/cert.pem, key.pem   the role's identity certificate and its private key
//   DIR/<role>/permissions.p7s     what the role may publish and subscribe, signed by the CA
//
// Roles: service (the bench: writes telemetry, reads run requests), operator and ci (write run
// requests, read everything), viewer (reads telemetry only).

#include <array>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>

namespace legbench::telemetry {

inline constexpr std::array<std::string_view, 4> kSecurityRoles = {"service", "operator", "ci", "viewer"};

// A security folder or file that cannot be used: the message names the file and the fix.
class SecurityError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct SecurityIdentity {
  std::string role;
  std::filesystem::path identity_ca;           // DIR/ca/cert.pem
  std::filesystem::path permissions_ca;        // DIR/ca/cert.pem (the same lab CA)
  std::filesystem::path governance;            // DIR/governance.p7s
  std::filesystem::path identity_certificate;  // DIR/<role>/cert.pem
  std::filesystem::path private_key;           // DIR/<role>/key.pem
  std::filesystem::path permissions;           // DIR/<role>/permissions.p7s
};

bool is_security_role(std::string_view role);

// The files of `role` in `dir`, as absolute paths, each checked to be a readable regular file that
// looks like what it should be (a PEM certificate, a PEM private key, an S/MIME signed document).
// SecurityError "DIR/viewer/cert.pem: missing (...)" naming the first bad file, or the unknown role.
// The signatures and the chain are checked by Cyclone when a participant is made.
SecurityIdentity load_security_identity(const std::filesystem::path& dir, std::string_view role);

}  // namespace legbench::telemetry
