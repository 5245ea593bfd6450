#include "maglev/security/init.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <system_error>

#include "files.hpp"
#include "maglev/security/access_policy.hpp"
#include "maglev/security/check.hpp"
#include "maglev/security/layout.hpp"
#include "maglev/security/security_error.hpp"
#include "maglev/security/subject.hpp"
#include "pki.hpp"

namespace maglev::security {
namespace {

namespace fs = std::filesystem;

constexpr mode_t kPublicFile = 0644;
constexpr mode_t kSecretFile = 0600;

struct Authority {
  ossl::Certificate certificate;
  ossl::Key key;
};

void make_directory(const fs::path& dir, fs::perms perms) {
  std::error_code error;
  fs::create_directories(dir, error);
  if (error) throw SecurityError(dir, "cannot create the directory: " + error.message());
  fs::permissions(dir, perms, error);
  if (error) throw SecurityError(dir, "cannot set its permissions: " + error.message());
}

void write_governance(const SecurityLayout& layout, const AccessPolicy& policy,
                      const GovernanceOptions& options, const Authority& ca) {
  const std::string xml = governance_xml(policy, options);
  write_file(layout.governance_xml(), xml, kPublicFile);
  write_file(layout.governance_p7s(), pki::smime_sign(xml, ca.certificate.get(), ca.key.get()),
             kPublicFile);
}

void write_permissions(const SecurityLayout& layout, const IdentityRules& rules,
                       const std::string& lab, const Validity& validity, const Authority& ca) {
  const std::string xml = permissions_xml(rules, rfc2253({rules.name, lab}), validity);
  write_file(layout.permissions_xml(rules.name), xml, kPublicFile);
  write_file(layout.permissions_p7s(rules.name),
             pki::smime_sign(xml, ca.certificate.get(), ca.key.get()), kPublicFile);
}

void issue_identity(const SecurityLayout& layout, const std::string& name, const std::string& lab,
                    const Validity& validity, const Authority& ca) {
  make_directory(layout.identity(name), fs::perms::owner_all);
  const ossl::Key key = pki::generate_key();
  const ossl::Certificate certificate =
      pki::issue_certificate({name, lab}, key.get(), ca.certificate.get(), ca.key.get(), validity);
  write_file(layout.private_key(name), pki::to_pem(key.get()), kSecretFile);
  write_file(layout.certificate(name), pki::to_pem(certificate.get()), kPublicFile);
}

// Whether NAME's key and certificate in DIR can stay: readable, the CA's, matching, the
// right subject and valid now.
bool reusable_identity(const SecurityLayout& layout, const std::string& name,
                       const std::string& lab, X509* ca, TimePoint now) {
  try {
    const ossl::Certificate certificate = pki::read_certificate(layout.certificate(name));
    const ossl::Key key = pki::read_private_key(layout.private_key(name));
    return !pki::not_issued_by(certificate.get(), ca) &&
           pki::key_matches(certificate.get(), key.get()) &&
           pki::subject_text(certificate.get()) == rfc2253({name, lab}) &&
           pki::certificate_validity(certificate.get()).contains(now);
  } catch (const SecurityError&) {
    return false;
  }
}

bool holds_security_files(const SecurityLayout& layout) {
  for (const auto& path : {layout.ca_certificate(), layout.ca_key(), layout.governance_xml(),
                           layout.governance_p7s(), layout.identities()})
    if (fs::exists(path)) return true;
  return false;
}

}  // namespace

InitResult init_security(const fs::path& dir, const scenario::ScenarioPlan& plan,
                         const InitOptions& options) {
  if (!is_valid_name(options.lab))
    throw SecurityError(
        dir, "lab label '" + options.lab + "': expected 1 to 64 characters of [A-Za-z0-9_.-]");
  const AccessPolicy policy = access_policy(plan);
  const Validity validity = resolve_validity(options.validity, now_utc());
  const SecurityLayout layout{dir};
  if (holds_security_files(layout)) {
    if (!options.overwrite)
      throw SecurityError(dir,
                          "already holds a lab's security files: `update` keeps its CA, "
                          "--force replaces everything with a new CA");
    // Only the layout's own files: DIR may be a folder that holds other things too.
    for (const auto& path : {layout.ca_certificate(), layout.ca_key(), layout.governance_xml(),
                             layout.governance_p7s(), layout.identities()})
      fs::remove_all(path);
  }
  make_directory(dir, fs::perms::owner_all | fs::perms::group_read | fs::perms::group_exec |
                          fs::perms::others_read | fs::perms::others_exec);
  make_directory(layout.identities(), fs::perms::owner_all | fs::perms::group_read |
                                          fs::perms::group_exec | fs::perms::others_read |
                                          fs::perms::others_exec);

  Authority ca{nullptr, pki::generate_key()};
  ca.certificate = pki::issue_certificate({kCaCommonName, options.lab}, ca.key.get(), nullptr,
                                          nullptr, validity);
  write_file(layout.ca_key(), pki::to_pem(ca.key.get()), kSecretFile);
  write_file(layout.ca_certificate(), pki::to_pem(ca.certificate.get()), kPublicFile);
  write_governance(layout, policy, options.governance, ca);

  InitResult result{{}, validity, options.lab};
  for (const auto& rules : policy.identities) {
    issue_identity(layout, rules.name, options.lab, validity, ca);
    write_permissions(layout, rules, options.lab, validity, ca);
    result.identities.push_back(rules.name);
  }
  return result;
}

UpdateResult update_security(const fs::path& dir, const scenario::ScenarioPlan& plan,
                             const UpdateOptions& options) {
  const SecurityLayout layout{dir};
  Authority ca{pki::read_certificate(layout.ca_certificate()),
               pki::read_private_key(layout.ca_key())};
  pki::check_ca(ca.certificate.get(), layout.ca_certificate());
  if (!pki::key_matches(ca.certificate.get(), ca.key.get()))
    throw SecurityError(layout.ca_key(),
                        "is not the key of the CA certificate " + layout.ca_certificate().string());
  const std::string lab = pki::subject_unit(ca.certificate.get());
  if (!is_valid_name(lab))
    throw SecurityError(layout.ca_certificate(),
                        "its subject's OU '" + lab + "' is not a maglev lab label");
  const AccessPolicy policy = access_policy(plan);
  const TimePoint now = now_utc();
  const Validity validity = resolve_validity(options.validity, now);

  UpdateResult result{{}, {}, {}, validity, lab};
  make_directory(layout.identities(), fs::perms::owner_all | fs::perms::group_read |
                                          fs::perms::group_exec | fs::perms::others_read |
                                          fs::perms::others_exec);
  write_governance(layout, policy, options.governance, ca);
  for (const auto& rules : policy.identities) {
    if (reusable_identity(layout, rules.name, lab, ca.certificate.get(), now)) {
      result.kept.push_back(rules.name);
    } else {
      issue_identity(layout, rules.name, lab, validity, ca);
      result.issued.push_back(rules.name);
    }
    write_permissions(layout, rules, lab, validity, ca);
  }
  for (const auto& name : identity_names(dir)) {
    const bool wanted = std::any_of(policy.identities.begin(), policy.identities.end(),
                                    [&](const IdentityRules& rules) { return rules.name == name; });
    if (wanted) continue;
    fs::remove_all(layout.identity(name));
    result.removed.push_back(name);
    spdlog::warn(
        "maglev-security: removed identity '{}' (not in the scenario); copies of its files "
        "elsewhere stay valid until their permissions expire: only a new CA revokes them",
        name);
  }
  return result;
}

}  // namespace maglev::security
