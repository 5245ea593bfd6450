// Real Fast DDS 2.9.1 participants, in this process, using the generated files: what the
// governance and permissions allow is delivered, what they do not is refused by Fast DDS.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <openssl/pem.h>
#include <openssl/pkcs7.h>

#include <array>
#include <cstdio>
#include <random>

#include "dds_participant.hpp"
#include "maglev/security/access_policy.hpp"
#include "maglev/security/documents.hpp"
#include "maglev/security/init.hpp"
#include "maglev/security/layout.hpp"
#include "maglev/security/security_error.hpp"
#include "maglev_bogiePubSubTypes.h"
#include "maglev_commonPubSubTypes.h"
#include "maglev_maggyPubSubTypes.h"
#include "security_test_support.hpp"

namespace maglev::security {
namespace {

namespace fs = std::filesystem;
namespace dds = eprosima::fastdds::dds;
using namespace std::chrono_literals;
using test::matched;
using test::TestParticipant;
using test::wait_until;
using Clock = std::chrono::steady_clock;

constexpr auto kMatchTimeout = 20s;  // secured discovery on a loaded 2-core machine
constexpr auto kGrace = 1500ms;      // after a positive control has matched

dds::TypeSupport command_type() {
  return dds::TypeSupport(std::make_unique<bogie::CoilCommandPubSubType>().release());
}
dds::TypeSupport status_type() {
  return dds::TypeSupport(std::make_unique<control::ParticipantStatusPubSubType>().release());
}
dds::TypeSupport grant_type() {
  return dds::TypeSupport(std::make_unique<control::StepGrantPubSubType>().release());
}

// Every command the reader has, by its first voltage.
std::vector<double> take_commands(dds::DataReader* reader) {
  std::vector<double> voltages;
  bogie::CoilCommand sample;
  dds::SampleInfo info;
  while (reader->take_next_sample(&sample, &info) == test::ReturnCode::RETCODE_OK)
    if (info.valid_data) voltages.push_back(sample.voltage_v()[0]);
  return voltages;
}

// Writes `voltage` until the reader has it (volatile, reliable: the first samples after a
// one-sided match may be lost); returns every voltage the reader received meanwhile.
std::vector<double> deliver(dds::DataWriter* writer, dds::DataReader* reader, double voltage) {
  bogie::CoilCommand command;
  command.stamp().run_id(1);
  command.voltage_v() = {voltage, voltage, voltage, voltage};
  std::vector<double> received;
  wait_until(
      [&] {
        writer->write(&command);
        const auto got = take_commands(reader);
        received.insert(received.end(), got.begin(), got.end());
        return std::find(received.begin(), received.end(), voltage) != received.end();
      },
      kMatchTimeout);
  return received;
}

// `content` signed by the lab CA in `lab` as init signs the documents (S/MIME, detached,
// text): for documents init would never write.
std::string sign_with_lab_ca(const fs::path& lab, const std::string& content) {
  using Bio = std::unique_ptr<BIO, decltype(&BIO_free_all)>;
  const auto read_bio = [](const fs::path& file) {
    const std::string text = test::read_text(file);
    Bio bio(BIO_new(BIO_s_mem()), &BIO_free_all);
    BIO_write(bio.get(), text.data(), static_cast<int>(text.size()));
    return bio;
  };
  const SecurityLayout layout{lab};
  const std::unique_ptr<X509, decltype(&X509_free)> ca(
      PEM_read_bio_X509(read_bio(layout.ca_certificate()).get(), nullptr, nullptr, nullptr),
      &X509_free);
  const std::unique_ptr<EVP_PKEY, decltype(&EVP_PKEY_free)> key(
      PEM_read_bio_PrivateKey(read_bio(layout.ca_key()).get(), nullptr, nullptr, nullptr),
      &EVP_PKEY_free);
  const int flags = PKCS7_DETACHED | PKCS7_TEXT | PKCS7_STREAM;
  Bio data(BIO_new_mem_buf(content.data(), static_cast<int>(content.size())), &BIO_free_all);
  const std::unique_ptr<PKCS7, decltype(&PKCS7_free)> p7(
      PKCS7_sign(ca.get(), key.get(), nullptr, data.get(), flags), &PKCS7_free);
  Bio out(BIO_new(BIO_s_mem()), &BIO_free_all);
  if (!ca || !key || !p7 || SMIME_write_PKCS7(out.get(), p7.get(), data.get(), flags) != 1)
    throw std::runtime_error("cannot sign with the lab CA");
  BUF_MEM* buffer = nullptr;
  BIO_get_mem_ptr(out.get(), &buffer);
  return std::string(buffer->data, buffer->length);
}

std::string session_partition() {
  std::random_device random;
  return "maglev-run-1-" + std::to_string(random());
}

class SecuredDds : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    temp_ = std::make_unique<maglev::testing::TempDir>();
    InitOptions options;
    options.lab = "bogie_damped";
    init_security(lab(), test::bogie_damped().plan, options);
  }
  static void TearDownTestSuite() { temp_.reset(); }
  static fs::path lab() { return temp_->path("lab"); }
  static SecurityFiles files(const std::string& name) { return check_security_files(lab(), name); }

  // A participant of the lab on this test's domain and session partition.
  std::unique_ptr<TestParticipant> secured(const std::string& name,
                                           const std::string& partition = "") {
    auto participant = std::make_unique<TestParticipant>(
        domain_, name, files(name), partition.empty() ? partition_ : partition);
    EXPECT_TRUE(participant->created()) << name;
    return participant;
  }
  std::unique_ptr<TestParticipant> unsecured(const std::string& name) {
    return std::make_unique<TestParticipant>(domain_, name, std::nullopt, partition_);
  }

  static inline std::unique_ptr<maglev::testing::TempDir> temp_;
  static inline int next_offset_ = 60;
  const int domain_ = maglev::testing::test_domain(next_offset_++);
  const std::string partition_ = session_partition();
};

TEST_F(SecuredDds, ControllerCommandsReachTheAmplifierEncrypted) {
  const auto start = Clock::now();
  auto controller = secured("controller");
  auto amplifier = secured("amplifier");
  dds::DataWriter* writer = controller->writer("bogie/coil_command", command_type());
  dds::DataReader* reader = amplifier->reader("bogie/coil_command", command_type());
  ASSERT_NE(writer, nullptr);
  ASSERT_NE(reader, nullptr);
  ASSERT_TRUE(
      wait_until([&] { return matched(writer) == 1 && matched(reader) == 1; }, kMatchTimeout));
  std::printf("secured controller -> amplifier matched after %.0f ms\n",
              std::chrono::duration<double, std::milli>(Clock::now() - start).count());
  EXPECT_THAT(deliver(writer, reader, 12.5), ::testing::Contains(12.5));
}

TEST_F(SecuredDds, MatchTimeSecuredAgainstUnsecured) {
  // Printed, not asserted (docs/benchmarks.md): two participants, one writer and one reader,
  // from creation until both sides have matched.
  const auto pair_ms = [&](bool with_security) {
    const auto start = Clock::now();
    auto a = with_security ? secured("controller") : unsecured("controller");
    auto b = with_security ? secured("amplifier") : unsecured("amplifier");
    dds::DataWriter* writer = a->writer("bogie/coil_command", command_type());
    dds::DataReader* reader = b->reader("bogie/coil_command", command_type());
    EXPECT_TRUE(
        wait_until([&] { return matched(writer) == 1 && matched(reader) == 1; }, kMatchTimeout));
    return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
  };
  std::array<double, 3> secured_ms{}, unsecured_ms{};
  for (std::size_t i = 0; i < secured_ms.size(); ++i) {
    unsecured_ms[i] = pair_ms(false);
    secured_ms[i] = pair_ms(true);
  }
  std::printf("match time, ms: unsecured %.0f %.0f %.0f; secured %.0f %.0f %.0f\n", unsecured_ms[0],
              unsecured_ms[1], unsecured_ms[2], secured_ms[0], secured_ms[1], secured_ms[2]);
}

TEST_F(SecuredDds, AValidIdentityWithoutThePermissionCannotPublishCommands) {
  auto controller = secured("controller");
  auto amplifier = secured("amplifier");
  auto plant = secured("plant");
  auto recorder = secured("recorder");
  // Fast DDS refuses to create the writers: their permissions do not list the topic.
  EXPECT_EQ(plant->writer("bogie/coil_command", command_type()), nullptr);
  EXPECT_EQ(recorder->writer("bogie/coil_command", command_type()), nullptr);
  EXPECT_EQ(amplifier->writer("bogie/coil_command", command_type()), nullptr);
  // What they may do, they can: the plant publishes its truth, the recorder reads commands.
  EXPECT_NE(
      plant->writer("bogie/truth",
                    dds::TypeSupport(std::make_unique<bogie::PlantStatePubSubType>().release())),
      nullptr);
  dds::DataReader* recorded = recorder->reader("bogie/coil_command", command_type());
  ASSERT_NE(recorded, nullptr);
  dds::DataWriter* writer = controller->writer("bogie/coil_command", command_type());
  dds::DataReader* reader = amplifier->reader("bogie/coil_command", command_type());
  ASSERT_NE(writer, nullptr);
  ASSERT_NE(reader, nullptr);
  ASSERT_TRUE(wait_until(
      [&] { return matched(writer) == 2 && matched(reader) == 1 && matched(recorded) == 1; },
      kMatchTimeout));
  EXPECT_THAT(deliver(writer, reader, 3.0), ::testing::Contains(3.0));
  std::this_thread::sleep_for(kGrace);
  EXPECT_EQ(matched(reader), 1);  // the controller's writer, nobody else's
}

TEST_F(SecuredDds, AParticipantWithoutCredentialsNeverMatches) {
  auto controller = secured("controller");
  auto amplifier = secured("amplifier");
  dds::DataWriter* writer = controller->writer("bogie/coil_command", command_type());
  dds::DataReader* reader = amplifier->reader("bogie/coil_command", command_type());
  ASSERT_TRUE(
      wait_until([&] { return matched(writer) == 1 && matched(reader) == 1; }, kMatchTimeout));
  EXPECT_THAT(deliver(writer, reader, 7.0), ::testing::Contains(7.0));
  {
    // A forger: nothing stops it locally, but its commands never reach the amplifier.
    auto intruder = unsecured("intruder");
    dds::DataWriter* forged = intruder->writer("bogie/coil_command", command_type());
    ASSERT_NE(forged, nullptr);
    bogie::CoilCommand bad;
    bad.voltage_v() = {-24.0, -24.0, -24.0, -24.0};
    const auto until = Clock::now() + kGrace;
    while (Clock::now() < until) {
      forged->write(&bad);
      std::this_thread::sleep_for(20ms);
    }
    EXPECT_EQ(matched(forged), 0);
    EXPECT_EQ(matched(reader), 1);
    EXPECT_THAT(take_commands(reader), ::testing::Not(::testing::Contains(-24.0)));
  }
  // An eavesdropper: the commands never reach it.
  auto eavesdropper = unsecured("eavesdropper");
  dds::DataReader* tap = eavesdropper->reader("bogie/coil_command", command_type());
  ASSERT_NE(tap, nullptr);
  bogie::CoilCommand command;
  command.voltage_v() = {5.0, 5.0, 5.0, 5.0};
  const auto until = Clock::now() + kGrace;
  while (Clock::now() < until) {
    writer->write(&command);
    std::this_thread::sleep_for(20ms);
  }
  EXPECT_EQ(matched(tap), 0);
  EXPECT_EQ(matched(writer), 1);
  EXPECT_THAT(take_commands(tap), ::testing::IsEmpty());
  EXPECT_THAT(take_commands(reader), ::testing::Contains(5.0));
}

TEST_F(SecuredDds, AParticipantOfAnotherLabNeverMatches) {
  // The same names and label, another CA: its identity does not authenticate here.
  const maglev::testing::TempDir other;
  InitOptions options;
  options.lab = "bogie_damped";
  init_security(other.path("lab"), test::bogie_damped().plan, options);
  auto controller = secured("controller");
  auto amplifier = secured("amplifier");
  TestParticipant stranger(domain_, "controller",
                           check_security_files(other.path("lab"), "controller"), partition_);
  ASSERT_TRUE(stranger.created());
  dds::DataWriter* writer = controller->writer("bogie/coil_command", command_type());
  dds::DataWriter* foreign = stranger.writer("bogie/coil_command", command_type());
  dds::DataReader* reader = amplifier->reader("bogie/coil_command", command_type());
  ASSERT_NE(foreign, nullptr);
  ASSERT_TRUE(
      wait_until([&] { return matched(writer) == 1 && matched(reader) == 1; }, kMatchTimeout));
  std::this_thread::sleep_for(kGrace);
  EXPECT_EQ(matched(foreign), 0);
  EXPECT_EQ(matched(reader), 1);
}

TEST_F(SecuredDds, AStatusIsAcceptedOnlyFromTheParticipantItNames) {
  auto clock = secured("clock");
  auto controller = secured("controller");
  auto plant = secured("plant");
  const std::string controller_status = status_topic("controller");
  EXPECT_EQ(plant->writer(controller_status, status_type(), test::kControlWriterProfile), nullptr);
  dds::DataWriter* own =
      plant->writer(status_topic("plant"), status_type(), test::kControlWriterProfile);
  dds::DataWriter* genuine =
      controller->writer(controller_status, status_type(), test::kControlWriterProfile);
  ASSERT_NE(own, nullptr);
  ASSERT_NE(genuine, nullptr);
  // The clock reads every status topic (maglev/control/status/*).
  dds::DataReader* controller_reader =
      clock->reader(controller_status, status_type(), test::kControlReaderProfile);
  dds::DataReader* plant_reader =
      clock->reader(status_topic("plant"), status_type(), test::kControlReaderProfile);
  ASSERT_NE(controller_reader, nullptr);
  ASSERT_NE(plant_reader, nullptr);
  control::ParticipantStatus status;
  status.name("controller");
  status.state(control::READY);
  ASSERT_EQ(genuine->write(&status), true);
  status.name("plant");
  ASSERT_EQ(own->write(&status), true);
  // Transient-local: both arrive once matched.
  const auto received = [](dds::DataReader* reader, const std::string& name) {
    return wait_until(
        [&] {
          control::ParticipantStatus sample;
          dds::SampleInfo info;
          while (reader->take_next_sample(&sample, &info) == test::ReturnCode::RETCODE_OK)
            if (info.valid_data && sample.name() == name) return true;
          return false;
        },
        kMatchTimeout);
  };
  EXPECT_TRUE(received(controller_reader, "controller"));
  EXPECT_TRUE(received(plant_reader, "plant"));
  EXPECT_EQ(matched(controller_reader), 1);
  // Nobody but the clock may publish grants; everybody reads them.
  EXPECT_EQ(controller->writer(kGrantTopic, grant_type(), test::kControlWriterProfile), nullptr);
  EXPECT_NE(clock->writer(kGrantTopic, grant_type(), test::kControlWriterProfile), nullptr);
  EXPECT_NE(plant->reader(kGrantTopic, grant_type(), test::kControlReaderProfile), nullptr);
  // A participant does not read the others' status.
  EXPECT_EQ(plant->reader(controller_status, status_type(), test::kControlReaderProfile), nullptr);
}

TEST_F(SecuredDds, TheObserverReadsAndCannotWrite) {
  auto controller = secured("controller");
  auto observer = secured("observer");
  for (const std::string topic : {"bogie/coil_command", "bogie/gaps"})
    EXPECT_EQ(observer->writer(topic, command_type()), nullptr) << topic;
  EXPECT_EQ(observer->writer(kGrantTopic, grant_type(), test::kControlWriterProfile), nullptr);
  EXPECT_EQ(observer->writer(status_topic("observer"), status_type(), test::kControlWriterProfile),
            nullptr);
  EXPECT_NE(observer->reader(kGrantTopic, grant_type(), test::kControlReaderProfile), nullptr);
  EXPECT_NE(observer->reader(status_topic("plant"), status_type(), test::kControlReaderProfile),
            nullptr);
  dds::DataWriter* writer = controller->writer("bogie/coil_command", command_type());
  dds::DataReader* reader = observer->reader("bogie/coil_command", command_type());
  ASSERT_NE(writer, nullptr);
  ASSERT_NE(reader, nullptr);
  ASSERT_TRUE(
      wait_until([&] { return matched(writer) == 1 && matched(reader) == 1; }, kMatchTimeout));
  EXPECT_THAT(deliver(writer, reader, 1.5), ::testing::Contains(1.5));
}

TEST_F(SecuredDds, OnlyTheRunPartitionsAreAllowed) {
  auto in_run = secured("controller", "maglev-run-42");
  EXPECT_NE(in_run->writer("bogie/coil_command", command_type()), nullptr);
  // An allow rule covers only the partitions it names: the default partition is not among them.
  TestParticipant default_partition(domain_, "controller", files("controller"), "");
  ASSERT_TRUE(default_partition.created());
  EXPECT_EQ(default_partition.writer("bogie/coil_command", command_type()), nullptr);
  auto elsewhere = secured("controller", "bench-2");
  EXPECT_EQ(elsewhere->writer("bogie/coil_command", command_type()), nullptr);
}

TEST_F(SecuredDds, FastDdsItselfRefusesTamperedOrMismatchedFiles) {
  // Files our check would refuse, handed to Fast DDS directly: it fails closed too.
  const maglev::testing::TempDir temp;
  const fs::path copy = temp.path("lab");
  fs::copy(lab(), copy, fs::copy_options::recursive);
  const SecurityLayout layout{copy};
  SecurityFiles controller = check_security_files(copy, "controller");
  {
    SecurityFiles foreign = controller;  // the plant's permissions for the controller's identity
    foreign.permissions = fs::absolute(layout.permissions_p7s("plant"));
    TestParticipant participant(domain_, "controller", foreign, partition_);
    EXPECT_FALSE(participant.created());
  }
  {
    SecurityFiles swapped = controller;  // another identity's key
    swapped.private_key = fs::absolute(layout.private_key("plant"));
    TestParticipant participant(domain_, "controller", swapped, partition_);
    EXPECT_FALSE(participant.created());
  }
  std::string governance = test::read_text(layout.governance_p7s());
  governance[governance.find("<allow_unauthenticated_participants>false") + 37] = 't';
  test::write_text(layout.governance_p7s(), governance);
  TestParticipant tampered(domain_, "controller", controller, partition_);
  EXPECT_FALSE(tampered.created());
  EXPECT_THROW(check_security_files(copy, "controller"), SecurityError);
}

TEST_F(SecuredDds, FastDdsComparesTheSubjectInRfc2253Order) {
  // Fast DDS 2.9.1 matches a grant against the certificate subject printed in RFC 2253 —
  // CN=…,OU=…,O=… for a certificate made O, OU, CN — part by part, in order, spaces trimmed.
  const maglev::testing::TempDir temp;
  const fs::path copy = temp.path("lab");
  fs::copy(lab(), copy, fs::copy_options::recursive);
  const SecurityLayout layout{copy};
  const AccessPolicy policy = access_policy(test::bogie_damped().plan);
  const SecurityFiles controller = check_security_files(copy, "controller");
  const auto created_with_subject = [&](const std::string& subject) {
    test::write_text(layout.permissions_p7s("controller"),
                     sign_with_lab_ca(copy, permissions_xml(policy.identity("controller"), subject,
                                                            controller.permissions_validity)));
    TestParticipant participant(domain_, "controller", controller, partition_);
    return participant.created();
  };
  EXPECT_TRUE(created_with_subject("CN=controller,OU=bogie_damped,O=maglev"));
  EXPECT_TRUE(created_with_subject("CN=controller, OU=bogie_damped, O=maglev"));
  EXPECT_FALSE(created_with_subject("CN=controller,O=maglev,OU=bogie_damped"));
  EXPECT_FALSE(created_with_subject("O=maglev,OU=bogie_damped,CN=controller"));
  EXPECT_FALSE(created_with_subject("CN=plant,OU=bogie_damped,O=maglev"));
}

TEST(SecuredRigDds, TheBridgeTakesCommandsOnlyFromTheController) {
  const maglev::testing::TempDir temp;
  const auto loaded = test::maggy_rig(temp);
  InitOptions options;
  options.lab = loaded.scenario.name();
  init_security(temp.path("lab"), loaded.plan, options);
  const int domain = maglev::testing::test_domain(80);
  const std::string partition = session_partition();
  const auto identity = [&](const std::string& name) {
    return std::make_unique<TestParticipant>(
        domain, name, check_security_files(temp.path("lab"), name), partition);
  };
  auto controller = identity("controller");
  auto bridge = identity("bridge");
  auto recorder = identity("recorder");
  const auto pwm_type = [] {
    return dds::TypeSupport(std::make_unique<maggy::PwmCommandPubSubType>().release());
  };
  EXPECT_EQ(bridge->writer("maggy/pwm_command", pwm_type()), nullptr);
  EXPECT_EQ(recorder->writer("maggy/pwm_command", pwm_type()), nullptr);
  dds::DataWriter* writer = controller->writer("maggy/pwm_command", pwm_type());
  dds::DataReader* reader = bridge->reader("maggy/pwm_command", pwm_type());
  ASSERT_NE(writer, nullptr);
  ASSERT_NE(reader, nullptr);
  ASSERT_TRUE(
      wait_until([&] { return matched(writer) == 1 && matched(reader) == 1; }, kMatchTimeout));
  maggy::PwmCommand command;
  command.duty() = {100, -200, 300, -400};
  bool received = false;
  wait_until(
      [&] {
        writer->write(&command);
        maggy::PwmCommand sample;
        dds::SampleInfo info;
        while (reader->take_next_sample(&sample, &info) == test::ReturnCode::RETCODE_OK)
          received = received || (info.valid_data && sample.duty()[3] == -400);
        return received;
      },
      kMatchTimeout);
  EXPECT_TRUE(received);
  EXPECT_EQ(matched(reader), 1);
}

}  // namespace
}  // namespace maglev::security
