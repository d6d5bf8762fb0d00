// The governance and permissions documents: see security_documents.h and docs/security.md.

#include <legbench/bench/telemetry/security_documents.h>

#include <ctime>
#include <stdexcept>

namespace legbench::telemetry {
namespace {

std::string domains() {
  return "<domains><id_range><min>" + std::to_string(kFirstDomainId) + "</min><max>" + std::to_string(kLastDomainId) +
         "</max></id_range></domains>";
}

std::string topics(std::string_view pattern) { return "<topics><topic>" + std::string(pattern) + "</topic></topics>"; }

std::string request_topics() {
  std::string text = "<topics>";
  for (std::string_view topic : kRequestTopics) text += "<topic>" + std::string(topic) + "</topic>";
  return text + "</topics>";
}

std::string rule(std::string_view kind, const std::string& body) {
  return "      <" + std::string(kind) + ">\n        " + domains() + "\n" + body + "      </" + std::string(kind) + ">\n";
}

// Text as XML character data (the subject is checked where it is made; quoted here all the same).
std::string xml_text(std::string_view text) {
  std::string out;
  for (const char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string line(const std::string& element) { return "        " + element + "\n"; }

// The rules of a role, in order. Cyclone's access control decides a topic by the first rule with any
// criterion (publish or subscribe) that names it, and a reader or writer by the first rule with a
// criterion of its kind that names it: so a rule that allows comes before a deny rule on the same
// topic wherever the topic itself must stay allowed (the service subscribes the request topics it may
// not publish), and a deny rule comes first where the topic is to be refused outright (the viewer).
std::string rules_of(std::string_view role) {
  if (role == "service") {
    return rule("allow_rule", line("<subscribe>" + request_topics() + "</subscribe>")) +
           rule("deny_rule", line("<publish>" + request_topics() + "</publish>")) +
           rule("allow_rule", line("<publish>" + topics(kEveryLegbenchTopic) + "</publish>"));
  }
  if (role == "operator" || role == "ci") {
    return rule("allow_rule", line("<publish>" + request_topics() + "</publish>") +
                                  line("<subscribe>" + topics(kEveryLegbenchTopic) + "</subscribe>"));
  }
  if (role == "viewer") {
    return rule("deny_rule", line("<subscribe>" + request_topics() + "</subscribe>")) +
           rule("allow_rule", line("<subscribe>" + topics(kEveryLegbenchTopic) + "</subscribe>"));
  }
  throw std::invalid_argument("permissions_xml: unknown role \"" + std::string(role) + "\"");
}

constexpr const char* kHeader = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
                                "<dds xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\"\n";

}  // namespace

std::string xml_date_time(std::chrono::system_clock::time_point time) {
  const std::time_t t = std::chrono::system_clock::to_time_t(time);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return text;
}

std::string governance_xml() {
  return std::string(kHeader) +
         "     xsi:noNamespaceSchemaLocation=\"http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd\">\n"
         "  <domain_access_rules>\n"
         "    <domain_rule>\n"
         "      " + domains() + "\n"
         "      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>\n"
         "      <enable_join_access_control>true</enable_join_access_control>\n"
         "      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>\n"
         "      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>\n"
         "      <rtps_protection_kind>NONE</rtps_protection_kind>\n"
         "      <topic_access_rules>\n"
         "        <topic_rule>\n"
         "          <topic_expression>" + std::string(kEveryLegbenchTopic) + "</topic_expression>\n"
         "          <enable_discovery_protection>true</enable_discovery_protection>\n"
         "          <enable_liveliness_protection>true</enable_liveliness_protection>\n"
         "          <enable_read_access_control>true</enable_read_access_control>\n"
         "          <enable_write_access_control>true</enable_write_access_control>\n"
         "          <metadata_protection_kind>ENCRYPT</metadata_protection_kind>\n"
         "          <data_protection_kind>ENCRYPT</data_protection_kind>\n"
         "        </topic_rule>\n"
         "      </topic_access_rules>\n"
         "    </domain_rule>\n"
         "  </domain_access_rules>\n"
         "</dds>\n";
}

std::string permissions_xml(std::string_view role, std::string_view subject_name,
                            std::chrono::system_clock::time_point not_before,
                            std::chrono::system_clock::time_point not_after) {
  return std::string(kHeader) +
         "     xsi:noNamespaceSchemaLocation=\"http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd\">\n"
         "  <permissions>\n"
         "    <grant name=\"legbench_" + std::string(role) + "\">\n"
         "      <subject_name>" + xml_text(subject_name) + "</subject_name>\n"
         "      <validity>\n"
         "        <not_before>" + xml_date_time(not_before) + "</not_before>\n"
         "        <not_after>" + xml_date_time(not_after) + "</not_after>\n"
         "      </validity>\n" +
         rules_of(role) +
         "      <default>DENY</default>\n"
         "    </grant>\n"
         "  </permissions>\n"
         "</dds>\n";
}

}  // namespace legbench::telemetry
