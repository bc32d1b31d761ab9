// DDS that cannot start gives TelemetryError with a message naming the cause.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>

#include "dds_common.hpp"
#include "mpos/telemetry/publisher.hpp"
#include "mpos/telemetry/subscriber.hpp"
#include "test_support.hpp"

namespace mpos::telemetry {
namespace {

using ::testing::HasSubstr;
using testing::test_config;

std::string error_of(const TelemetryConfig& config) {
  try {
    const Publisher pub(config);
  } catch (const TelemetryError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(TelemetryStartup, UnknownConfigurationElementIsNamed) {
  TelemetryConfig config = test_config(testing::kDomainBadXml);
  config.dds_config_xml =
      R"(<CycloneDDS><Domain id="any"><General><NoSuchSetting>1</NoSuchSetting></General>)"
      R"(</Domain></CycloneDDS>)";
  const std::string msg = error_of(config);
  EXPECT_THAT(msg, HasSubstr("domain " + std::to_string(config.domain_id)));
  EXPECT_THAT(msg, HasSubstr("NoSuchSetting"));
  EXPECT_THAT(msg, HasSubstr("unknown element"));
}

TEST(TelemetryStartup, MissingInterfaceIsNamed) {
  TelemetryConfig config = test_config(testing::kDomainBadInterface);
  config.interface = "mpos-nope0";
  const std::string msg = error_of(config);
  EXPECT_THAT(msg, HasSubstr("interface \"mpos-nope0\""));
  EXPECT_THAT(msg, HasSubstr("does not match an available interface"));
  // The subscriber fails the same way, and the domain can be used afterwards.
  EXPECT_THROW(const Subscriber sub(config), TelemetryError);
  config.interface = "lo";
  EXPECT_NO_THROW(const Publisher pub(config));
}

TEST(TelemetryStartup, OneDomainOneConfigurationPerProcess) {
  TelemetryConfig config = test_config(testing::kDomainConflict);
  const Publisher pub(config);
  EXPECT_NO_THROW(const Subscriber same(config));
  config.dds_config_xml = "<CycloneDDS><Domain><General/></Domain></CycloneDDS>";
  const std::string msg = error_of(config);
  EXPECT_THAT(msg, HasSubstr("domain " + std::to_string(config.domain_id) +
                             " is already in use in this process"));
}

TEST(TelemetryStartup, LoopbackConfigurationRestrictsToTheInterface) {
  TelemetryConfig config = test_config(testing::kDomainShared);
  const std::string xml = detail::cyclone_config(config);
  EXPECT_THAT(xml, HasSubstr(R"(<NetworkInterface name="lo"/>)"));
  EXPECT_THAT(xml, HasSubstr("<AllowMulticast>false</AllowMulticast>"));
  EXPECT_THAT(xml, HasSubstr(R"(<Peer address="127.0.0.1"/>)"));
  EXPECT_THAT(xml, HasSubstr("<ParticipantIndex>auto</ParticipantIndex>"));
  config.interface = "127.0.0.1";
  EXPECT_THAT(detail::cyclone_config(config),
              HasSubstr(R"(<NetworkInterface address="127.0.0.1"/>)"));
  config.interface = "a\"<b";
  EXPECT_THAT(detail::cyclone_config(config), HasSubstr("name=\"a&quot;&lt;b\""));
  config.dds_config_xml = "<CycloneDDS/>";
  EXPECT_THAT(detail::cyclone_config(config), HasSubstr("</CycloneDDS>,<CycloneDDS/>"));
}

}  // namespace
}  // namespace mpos::telemetry
