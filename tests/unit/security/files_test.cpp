// The lab's security files: what init and update write, and every way check_security_files
// fails closed, naming the file.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <openssl/pem.h>
#include <openssl/x509v3.h>
#include <sys/stat.h>

#include <memory>

#include "maglev/security/check.hpp"
#include "maglev/security/fastdds_properties.hpp"
#include "maglev/security/init.hpp"
#include "maglev/security/layout.hpp"
#include "maglev/security/security_error.hpp"
#include "security_test_support.hpp"

namespace maglev::security {
namespace {

namespace fs = std::filesystem;
using test::read_text;
using test::write_text;
using ::testing::AllOf;
using ::testing::ElementsAre;
using ::testing::HasSubstr;

InitOptions lab_options(std::string lab = "bogie_damped") {
  InitOptions options;
  options.lab = std::move(lab);
  return options;
}

// The error check_security_files throws, or a failure when it does not.
SecurityError failure_of(const fs::path& dir, const std::string& name) {
  try {
    check_security_files(dir, name);
  } catch (const SecurityError& error) {
    return error;
  }
  ADD_FAILURE() << "check_security_files(" << dir << ", " << name << ") accepted the files";
  return SecurityError(dir, "accepted");
}

// Flips one byte of `file` at the first occurrence of `needle` (+ offset).
void tamper(const fs::path& file, const std::string& needle, std::size_t offset = 0) {
  std::string text = read_text(file);
  const std::size_t at = text.find(needle);
  ASSERT_NE(at, std::string::npos) << needle << " not in " << file;
  text[at + offset] = static_cast<char>(text[at + offset] ^ 0x01);
  write_text(file, text);
}

class LabFilesTest : public ::testing::Test {
 protected:
  void SetUp() override { init_security(dir_, plan_, lab_options()); }

  const maglev::testing::TempDir temp_;
  const fs::path dir_ = temp_.path("lab");
  const SecurityLayout layout_{dir_};
  const scenario::ScenarioPlan plan_ = test::bogie_damped().plan;
};

TEST_F(LabFilesTest, InitWritesTheLayoutAndEveryIdentityChecks) {
  for (const auto& file : {layout_.ca_certificate(), layout_.ca_key(), layout_.governance_xml(),
                           layout_.governance_p7s()})
    EXPECT_TRUE(fs::is_regular_file(file)) << file;
  EXPECT_THAT(identity_names(dir_), ElementsAre("amplifier", "clock", "controller", "observer",
                                                "plant", "recorder", "sensors"));
  for (const auto& name : identity_names(dir_)) {
    const SecurityFiles files = check_security_files(dir_, name);
    EXPECT_EQ(files.subject, "CN=" + name + ",OU=bogie_damped,O=maglev");
    EXPECT_EQ(files.certificate, fs::absolute(layout_.certificate(name)).lexically_normal());
    EXPECT_EQ(files.permissions, fs::absolute(layout_.permissions_p7s(name)).lexically_normal());
    EXPECT_EQ(files.certificate_validity.not_after - files.certificate_validity.not_before,
              std::chrono::days(365));
    EXPECT_EQ(files.permissions_validity.not_before, files.certificate_validity.not_before);
    EXPECT_EQ(files.permissions_validity.not_after, files.certificate_validity.not_after);
    struct stat info {};
    ASSERT_EQ(::stat(layout_.private_key(name).c_str(), &info), 0);
    EXPECT_EQ(info.st_mode & 0777, 0600u) << name;
  }
  struct stat info {};
  ASSERT_EQ(::stat(layout_.ca_key().c_str(), &info), 0);
  EXPECT_EQ(info.st_mode & 0777, 0600u);
  const LabFiles lab = check_lab_files(dir_);
  EXPECT_EQ(lab.ca_subject, "CN=maglev-lab-ca,OU=bogie_damped,O=maglev");
  EXPECT_EQ(lab.lab, "bogie_damped");
}

TEST_F(LabFilesTest, TheCaHasTheCriticalExtensionsOpenSsl3Requires) {
  const std::string pem = read_text(layout_.ca_certificate());
  std::unique_ptr<BIO, decltype(&BIO_free)> bio(
      BIO_new_mem_buf(pem.data(), static_cast<int>(pem.size())), &BIO_free);
  std::unique_ptr<X509, decltype(&X509_free)> ca(
      PEM_read_bio_X509(bio.get(), nullptr, nullptr, nullptr), &X509_free);
  ASSERT_TRUE(ca);
  for (const int nid : {NID_basic_constraints, NID_key_usage}) {
    const int index = X509_get_ext_by_NID(ca.get(), nid, -1);
    ASSERT_GE(index, 0) << OBJ_nid2sn(nid);
    EXPECT_EQ(X509_EXTENSION_get_critical(X509_get_ext(ca.get(), index)), 1) << OBJ_nid2sn(nid);
  }
  EXPECT_EQ(X509_check_ca(ca.get()), 1);
  const std::uint32_t usage = X509_get_key_usage(ca.get());
  EXPECT_NE(usage & KU_KEY_CERT_SIGN, 0u);
  EXPECT_NE(usage & KU_CRL_SIGN, 0u);
  EXPECT_EQ(X509_get_signature_nid(ca.get()), NID_ecdsa_with_SHA256);
}

TEST_F(LabFilesTest, DocumentsSayWhatThePolicySays) {
  const std::string governance = read_text(layout_.governance_xml());
  EXPECT_THAT(governance, AllOf(HasSubstr("<allow_unauthenticated_participants>false<"),
                                HasSubstr("<enable_join_access_control>true<"),
                                HasSubstr("<discovery_protection_kind>ENCRYPT<"),
                                HasSubstr("<liveliness_protection_kind>ENCRYPT<"),
                                HasSubstr("<rtps_protection_kind>NONE<")));
  // First match wins: the command topic and the control topics before the catch-all.
  const auto command = governance.find("<topic_expression>bogie/coil_command<");
  const auto control = governance.find("<topic_expression>maglev/control/*<");
  const auto any = governance.find("<topic_expression>*<");
  ASSERT_NE(command, std::string::npos);
  EXPECT_LT(command, control);
  EXPECT_LT(control, any);
  EXPECT_THAT(governance.substr(any), HasSubstr("<data_protection_kind>NONE<"));
  EXPECT_THAT(governance.substr(command, control - command),
              AllOf(HasSubstr("<metadata_protection_kind>ENCRYPT<"),
                    HasSubstr("<data_protection_kind>ENCRYPT<")));
  const std::string permissions = read_text(layout_.permissions_xml("amplifier"));
  EXPECT_THAT(
      permissions,
      AllOf(HasSubstr("<subject_name>CN=amplifier,OU=bogie_damped,O=maglev<"),
            HasSubstr("<partition>maglev-run-*</partition>"), HasSubstr("<default>DENY</default>"),
            HasSubstr("<topic>bogie/coil_current<"), HasSubstr("<topic>bogie/coil_command<")));
  // The S/MIME file Fast DDS loads carries the same text, signed.
  const std::string signed_file = read_text(layout_.permissions_p7s("amplifier"));
  EXPECT_THAT(signed_file,
              AllOf(HasSubstr("multipart/signed"), HasSubstr("Content-Type: text/plain"),
                    HasSubstr("<subject_name>CN=amplifier,OU=bogie_damped,O=maglev<")));
}

TEST_F(LabFilesTest, FastDdsPropertiesNameTheCheckedFiles) {
  const SecurityFiles files = check_security_files(dir_, "controller");
  const auto properties = fastdds_security_properties(files);
  const std::map<std::string, std::string> map(properties.begin(), properties.end());
  EXPECT_EQ(map.size(), properties.size());
  const std::string root = "file://" + fs::absolute(dir_).lexically_normal().string();
  EXPECT_EQ(map.at("dds.sec.auth.plugin"), "builtin.PKI-DH");
  EXPECT_EQ(map.at("dds.sec.auth.builtin.PKI-DH.identity_ca"), root + "/ca.cert.pem");
  EXPECT_EQ(map.at("dds.sec.auth.builtin.PKI-DH.identity_certificate"),
            root + "/identities/controller/cert.pem");
  EXPECT_EQ(map.at("dds.sec.auth.builtin.PKI-DH.private_key"),
            root + "/identities/controller/key.pem");
  EXPECT_EQ(map.at("dds.sec.access.plugin"), "builtin.Access-Permissions");
  EXPECT_EQ(map.at("dds.sec.access.builtin.Access-Permissions.permissions_ca"),
            root + "/ca.cert.pem");
  EXPECT_EQ(map.at("dds.sec.access.builtin.Access-Permissions.governance"),
            root + "/governance.p7s");
  EXPECT_EQ(map.at("dds.sec.access.builtin.Access-Permissions.permissions"),
            root + "/identities/controller/permissions.p7s");
  EXPECT_EQ(map.at("dds.sec.crypto.plugin"), "builtin.AES-GCM-GMAC");
}

TEST_F(LabFilesTest, MissingFilesAreNamed) {
  for (const fs::path& file :
       {layout_.ca_certificate(), layout_.governance_p7s(), layout_.governance_xml(),
        layout_.certificate("controller"), layout_.private_key("controller"),
        layout_.permissions_p7s("controller"), layout_.permissions_xml("controller")}) {
    const std::string saved = read_text(file);
    fs::remove(file);
    const SecurityError error = failure_of(dir_, "controller");
    EXPECT_EQ(error.file(), fs::absolute(file).lexically_normal());
    EXPECT_THAT(error.what(), HasSubstr(": missing"));
    write_text(file, saved);
  }
  EXPECT_NO_THROW(check_security_files(dir_, "controller"));
  EXPECT_THAT(failure_of(temp_.path("nowhere"), "controller").what(),
              HasSubstr("nowhere: no such directory"));
}

TEST_F(LabFilesTest, UnknownIdentityListsTheOnesThere) {
  const SecurityError error = failure_of(dir_, "intruder");
  EXPECT_THAT(error.what(),
              AllOf(HasSubstr("identities/intruder: no identity 'intruder'"),
                    HasSubstr("(it has: amplifier, clock, controller, observer, plant, recorder, "
                              "sensors)")));
}

TEST_F(LabFilesTest, UnparsablePem) {
  write_text(layout_.certificate("plant"), "-----BEGIN CERTIFICATE-----\nnot base64\n");
  EXPECT_THAT(failure_of(dir_, "plant").what(), HasSubstr("cert.pem: not a PEM certificate"));
  write_text(layout_.private_key("sensors"), "garbage");
  EXPECT_THAT(failure_of(dir_, "sensors").what(),
              HasSubstr("key.pem: not an unencrypted PEM private key"));
}

TEST_F(LabFilesTest, CaThatIsNotACa) {
  fs::copy_file(layout_.certificate("plant"), layout_.ca_certificate(),
                fs::copy_options::overwrite_existing);
  const SecurityError error = failure_of(dir_, "plant");
  EXPECT_EQ(error.file(), fs::absolute(layout_.ca_certificate()).lexically_normal());
  EXPECT_THAT(error.what(), HasSubstr("not a CA certificate: it needs basicConstraints"));
}

TEST_F(LabFilesTest, SwappedKey) {
  fs::copy_file(layout_.private_key("plant"), layout_.private_key("controller"),
                fs::copy_options::overwrite_existing);
  const SecurityError error = failure_of(dir_, "controller");
  EXPECT_EQ(error.file().filename(), "key.pem");
  EXPECT_THAT(error.what(), AllOf(HasSubstr("identities/controller/key.pem: is not the key of "
                                            "the certificate"),
                                  HasSubstr("identities/controller/cert.pem")));
}

TEST_F(LabFilesTest, TamperedGovernanceByOneByte) {
  tamper(layout_.governance_p7s(), "<enable_join_access_control>true", 29);  // true -> tsue
  const SecurityError error = failure_of(dir_, "plant");
  EXPECT_EQ(error.file().filename(), "governance.p7s");
  EXPECT_THAT(error.what(), HasSubstr("its signature does not match its content: the file was "
                                      "altered after signing"));
}

TEST_F(LabFilesTest, TamperedPermissionsByOneByte) {
  tamper(layout_.permissions_p7s("plant"), "<topic>bogie/truth", 7);  // b -> c
  const SecurityError error = failure_of(dir_, "plant");
  EXPECT_EQ(error.file(), fs::absolute(layout_.permissions_p7s("plant")).lexically_normal());
  EXPECT_THAT(error.what(), HasSubstr("its signature does not match its content"));
  // A byte of the signature itself (in the base64 block before the closing boundary).
  init_security(dir_, plan_, [] {
    auto options = lab_options();
    options.overwrite = true;
    return options;
  }());
  const std::string text = read_text(layout_.permissions_p7s("sensors"));
  const std::size_t signature = text.find("smime.p7s");
  ASSERT_NE(signature, std::string::npos);
  tamper(layout_.permissions_p7s("sensors"), text.substr(signature + 200, 8));
  const SecurityError damaged = failure_of(dir_, "sensors");
  EXPECT_EQ(damaged.file().filename(), "permissions.p7s");
  EXPECT_THAT(damaged.what(), ::testing::AnyOf(HasSubstr("does not match its content"),
                                               HasSubstr("not a readable S/MIME"),
                                               HasSubstr("not signed by the lab CA")));
}

TEST_F(LabFilesTest, EditedReadableCopyIsNotWhatIsSigned) {
  tamper(layout_.permissions_xml("plant"), "<default>DENY", 10);
  EXPECT_THAT(failure_of(dir_, "plant").what(),
              AllOf(HasSubstr("plant/permissions.xml: differs from the content signed in"),
                    HasSubstr("participants load only the .p7s")));
}

TEST_F(LabFilesTest, PermissionsOfAnotherIdentity) {
  fs::copy_file(layout_.permissions_p7s("plant"), layout_.permissions_p7s("controller"),
                fs::copy_options::overwrite_existing);
  fs::copy_file(layout_.permissions_xml("plant"), layout_.permissions_xml("controller"),
                fs::copy_options::overwrite_existing);
  EXPECT_THAT(failure_of(dir_, "controller").what(),
              HasSubstr("controller/permissions.p7s: grants CN=plant,OU=bogie_damped,O=maglev, "
                        "not CN=controller,OU=bogie_damped,O=maglev"));
}

class TwoLabsTest : public LabFilesTest {
 protected:
  void SetUp() override {
    LabFilesTest::SetUp();
    init_security(other_, plan_, lab_options());  // same names and label, another CA
  }
  const fs::path other_ = temp_.path("other-lab");
  const SecurityLayout other_layout_{other_};
};

TEST_F(TwoLabsTest, PermissionsSignedByAnotherCa) {
  for (const auto& file : {&SecurityLayout::permissions_p7s, &SecurityLayout::permissions_xml})
    fs::copy_file((other_layout_.*file)("controller"), (layout_.*file)("controller"),
                  fs::copy_options::overwrite_existing);
  const SecurityError error = failure_of(dir_, "controller");
  EXPECT_EQ(error.file().filename(), "permissions.p7s");
  EXPECT_THAT(error.what(),
              AllOf(HasSubstr("not signed by the lab CA"),
                    HasSubstr("signed by CN=maglev-lab-ca,OU=bogie_damped,O=maglev")));
}

TEST_F(TwoLabsTest, GovernanceSignedByAnotherCa) {
  fs::copy_file(other_layout_.governance_p7s(), layout_.governance_p7s(),
                fs::copy_options::overwrite_existing);
  const SecurityError error = failure_of(dir_, "controller");
  EXPECT_EQ(error.file().filename(), "governance.p7s");
  EXPECT_THAT(error.what(), HasSubstr("not signed by the lab CA"));
}

TEST_F(TwoLabsTest, CertificateOfAnotherCa) {
  for (const auto& file : {&SecurityLayout::certificate, &SecurityLayout::private_key})
    fs::copy_file((other_layout_.*file)("controller"), (layout_.*file)("controller"),
                  fs::copy_options::overwrite_existing);
  const SecurityError error = failure_of(dir_, "controller");
  EXPECT_EQ(error.file().filename(), "cert.pem");
  EXPECT_THAT(error.what(), HasSubstr("controller/cert.pem: not issued by the lab CA"));
}

TEST(LabValidity, ExpiredLabNamesTheCaAndItsDates) {
  const maglev::testing::TempDir temp;
  auto options = lab_options();
  options.validity.not_before = parse_utc("2020-01-01");
  options.validity.not_after = parse_utc("2021-01-01T00:00:00Z");
  init_security(temp.path("lab"), test::bogie_damped().plan, options);
  const SecurityError error = failure_of(temp.path("lab"), "controller");
  EXPECT_EQ(error.file().filename(), "ca.cert.pem");
  EXPECT_THAT(error.what(), HasSubstr("the lab CA expired on 2021-01-01T00:00:00Z: valid "
                                      "2020-01-01T00:00:00Z .. 2021-01-01T00:00:00Z, now "));
}

TEST(LabValidity, NotYetValid) {
  const maglev::testing::TempDir temp;
  auto options = lab_options();
  options.validity.not_before = now_utc() + std::chrono::days(2);
  init_security(temp.path("lab"), test::bogie_damped().plan, options);
  EXPECT_THAT(failure_of(temp.path("lab"), "plant").what(),
              HasSubstr("ca.cert.pem: the lab CA is not valid yet"));
}

TEST(LabValidity, ExpiredIdentityAndExpiredPermissions) {
  // A lab made without `sensors`; an update with a past validity issues its certificate
  // (expired) and re-signs every permissions document (expired).
  const maglev::testing::TempDir temp;
  const fs::path dir = temp.path("lab");
  auto plan = test::bogie_damped().plan;
  auto without_sensors = plan;
  without_sensors.participants.erase(without_sensors.participants.begin() + 1);
  init_security(dir, without_sensors, lab_options());
  UpdateOptions update;
  update.validity.not_before = parse_utc("2020-01-01");
  update.validity.not_after = parse_utc("2021-01-01");
  const UpdateResult result = update_security(dir, plan, update);
  EXPECT_THAT(result.issued, ElementsAre("sensors"));
  const SecurityError certificate = failure_of(dir, "sensors");
  EXPECT_EQ(certificate.file().filename(), "cert.pem");
  EXPECT_THAT(certificate.what(),
              HasSubstr("identities/sensors/cert.pem: the certificate expired on "
                        "2021-01-01T00:00:00Z"));
  const SecurityError permissions = failure_of(dir, "plant");
  EXPECT_EQ(permissions.file().filename(), "permissions.p7s");
  EXPECT_THAT(permissions.what(),
              HasSubstr("the permissions grant for CN=plant,OU=bogie_damped,O=maglev expired on "
                        "2021-01-01T00:00:00Z"));
}

TEST_F(LabFilesTest, InitRefusesAnExistingLabUnlessOverwrite) {
  const std::string ca = read_text(layout_.ca_certificate());
  EXPECT_THAT(
      [&] { init_security(dir_, plan_, lab_options()); },
      ::testing::ThrowsMessage<SecurityError>(HasSubstr("already holds a lab's security files")));
  EXPECT_EQ(read_text(layout_.ca_certificate()), ca);
  write_text(dir_ / "notes.txt", "the lab's own file");
  auto options = lab_options("lab-7");
  options.overwrite = true;
  init_security(dir_, plan_, options);
  EXPECT_NE(read_text(layout_.ca_certificate()), ca);
  EXPECT_EQ(read_text(dir_ / "notes.txt"), "the lab's own file");
  EXPECT_EQ(check_security_files(dir_, "plant").subject, "CN=plant,OU=lab-7,O=maglev");
  EXPECT_THAT([&] { init_security(temp_.path("x"), plan_, lab_options("bad label")); },
              ::testing::ThrowsMessage<SecurityError>(HasSubstr("lab label 'bad label'")));
}

TEST_F(LabFilesTest, UpdateKeepsTheCaAndKeysAndFollowsTheScenario) {
  const std::string ca = read_text(layout_.ca_certificate());
  const std::string plant_key = read_text(layout_.private_key("plant"));
  auto changed = plan_;
  changed.participants[1].name = "gap_sensors";  // renamed: a new identity, the old one goes
  const UpdateResult result = update_security(dir_, changed, {});
  EXPECT_THAT(result.issued, ElementsAre("gap_sensors"));
  EXPECT_THAT(result.kept,
              ElementsAre("plant", "controller", "amplifier", "clock", "recorder", "observer"));
  EXPECT_THAT(result.removed, ElementsAre("sensors"));
  EXPECT_EQ(result.lab, "bogie_damped");
  EXPECT_EQ(read_text(layout_.ca_certificate()), ca);
  EXPECT_EQ(read_text(layout_.private_key("plant")), plant_key);
  EXPECT_FALSE(fs::exists(layout_.identity("sensors")));
  for (const auto& name : identity_names(dir_)) EXPECT_NO_THROW(check_security_files(dir_, name));
  EXPECT_THAT(read_text(layout_.permissions_xml("gap_sensors")),
              HasSubstr("<topic>maglev/control/status/gap_sensors</topic>"));
  // The CA's key is needed: without it nothing can be signed.
  fs::remove(layout_.ca_key());
  EXPECT_THAT([&] { update_security(dir_, changed, {}); },
              ::testing::ThrowsMessage<SecurityError>(HasSubstr("ca.key.pem: missing")));
}

TEST(LabFiles, MaggyRigLab) {
  const maglev::testing::TempDir temp;
  const auto loaded = test::maggy_rig(temp);
  init_security(temp.path("lab"), loaded.plan, lab_options(loaded.scenario.name()));
  EXPECT_THAT(identity_names(temp.path("lab")),
              ElementsAre("bridge", "clock", "controller", "observer", "recorder"));
  for (const auto& name : identity_names(temp.path("lab")))
    EXPECT_EQ(check_security_files(temp.path("lab"), name).subject,
              "CN=" + name + ",OU=maggy_rig,O=maglev");
  EXPECT_THAT(read_text(SecurityLayout{temp.path("lab")}.governance_xml()),
              HasSubstr("<topic_expression>maggy/pwm_command</topic_expression>"));
}

}  // namespace
}  // namespace maglev::security
