#pragma once
// The DDS Security governance and permissions documents of a legbench lab (OMG DDS Security 1.1,
// the builtin plugins' XML), as text to be signed by the lab CA (`legbench security init`). What
// they say, and why, is docs/security.md ("Roles" and "What is protected"). No Cyclone, no files.
//
// Access control is by topic name, the name given to dds_create_topic ("legbench/RunRequest", no
// prefix): the permissions match those names, with fnmatch patterns ("legbench/*").

#include <array>
#include <chrono>
#include <string>
#include <string_view>

namespace legbench::telemetry {

// The topics a client writes and the service reads: who may write them is who may move the leg.
inline constexpr std::array<std::string_view, 2> kRequestTopics = {"legbench/RunRequest", "legbench/RunCancel"};
// Every legbench topic, telemetry and the service's replies included.
inline constexpr std::string_view kEveryLegbenchTopic = "legbench/*";
// The domain ids the documents cover: all that Cyclone can use (its RTPS port mapping ends at 230).
inline constexpr int kFirstDomainId = 0;
inline constexpr int kLastDomainId = 230;

// The governance of every domain: authenticated participants only, discovery and liveliness
// encrypted, the legbench topics with read and write access control and their data and metadata
// encrypted (and so signed).
std::string governance_xml();

// The permissions of `role` (security_identity.h, kSecurityRoles) for the certificate whose subject
// is `subject_name` (RFC 2253, e.g. "CN=operator,OU=lab,O=legbench"), valid from `not_before` until
// `not_after`. std::invalid_argument for an unknown role.
std::string permissions_xml(std::string_view role, std::string_view subject_name,
                            std::chrono::system_clock::time_point not_before,
                            std::chrono::system_clock::time_point not_after);

// "2026-12-22T12:00:00Z": the permissions' validity format (xs:dateTime, UTC).
std::string xml_date_time(std::chrono::system_clock::time_point time);

}  // namespace legbench::telemetry
