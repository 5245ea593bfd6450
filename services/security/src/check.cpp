#include "maglev/security/check.hpp"

#include <tinyxml2.h>

#include <algorithm>
#include <system_error>

#include "files.hpp"
#include "maglev/security/layout.hpp"
#include "maglev/security/security_error.hpp"
#include "maglev/security/subject.hpp"
#include "pki.hpp"

namespace maglev::security {
namespace {

namespace fs = std::filesystem;

std::string period(const Validity& validity) {
  return format_utc(validity.not_before) + " .. " + format_utc(validity.not_after);
}

void check_dates(const fs::path& file, const std::string& what, const Validity& validity,
                 TimePoint now) {
  if (now < validity.not_before)
    throw SecurityError(
        file, what + " is not valid yet: valid " + period(validity) + ", now " + format_utc(now));
  if (now > validity.not_after)
    throw SecurityError(file, what + " expired on " + format_utc(validity.not_after) + ": valid " +
                                  period(validity) + ", now " + format_utc(now));
}

void check_algorithm(X509* certificate, const fs::path& file) {
  if (const std::string algorithm = pki::unsupported_signature_algorithm(certificate);
      !algorithm.empty())
    throw SecurityError(file,
                        "signature algorithm " + algorithm +
                            ": Fast DDS accepts ecdsa-with-SHA256 or sha256WithRSAEncryption");
}

// The readable copy next to a signed document must be what was signed: someone who edits the
// .xml expecting an effect is told that only the .p7s counts.
void check_copy(const fs::path& copy, const std::string& signed_content,
                const fs::path& signed_file) {
  std::string text = read_file(copy);
  std::erase(text, '\r');
  if (text != signed_content)
    throw SecurityError(copy, "differs from the content signed in " + signed_file.string() +
                                  " (edited after signing? participants load only the .p7s: "
                                  "re-sign with `maglev-security update`)");
}

const tinyxml2::XMLElement* child(const tinyxml2::XMLElement* parent, const char* name) {
  return parent == nullptr ? nullptr : parent->FirstChildElement(name);
}

std::string text_of(const tinyxml2::XMLElement* element) {
  return element == nullptr || element->GetText() == nullptr ? "" : element->GetText();
}

struct Grant {
  std::string subject;
  std::string not_before;
  std::string not_after;
};

std::vector<Grant> parse_grants(const std::string& content, const fs::path& file) {
  tinyxml2::XMLDocument document;
  if (document.Parse(content.data(), content.size()) != tinyxml2::XML_SUCCESS)
    throw SecurityError(file, std::string("its signed content is not XML: ") + document.ErrorStr());
  const tinyxml2::XMLElement* root = document.RootElement();
  const tinyxml2::XMLElement* permissions =
      root != nullptr && std::string_view(root->Name()) == "dds" ? child(root, "permissions")
                                                                 : nullptr;
  if (permissions == nullptr)
    throw SecurityError(file,
                        "its signed content is not a permissions document "
                        "(<dds><permissions>)");
  std::vector<Grant> grants;
  for (auto* grant = child(permissions, "grant"); grant != nullptr;
       grant = grant->NextSiblingElement("grant")) {
    const auto* validity = child(grant, "validity");
    grants.push_back({text_of(child(grant, "subject_name")), text_of(child(validity, "not_before")),
                      text_of(child(validity, "not_after"))});
  }
  if (grants.empty()) throw SecurityError(file, "its permissions document has no <grant>");
  return grants;
}

TimePoint grant_time(const std::string& text, const char* field, const fs::path& file) {
  const auto time = parse_utc(text);
  if (!time)
    throw SecurityError(file, std::string("its grant's <") + field + "> '" + text +
                                  "': expected YYYY-MM-DDTHH:MM:SS");
  return *time;
}

std::string joined(const std::vector<std::string>& names) {
  std::string text;
  for (const auto& name : names) text += (text.empty() ? "" : ", ") + name;
  return text.empty() ? "none" : text;
}

}  // namespace

std::vector<std::string> identity_names(const fs::path& dir) {
  std::vector<std::string> names;
  std::error_code error;
  for (const auto& entry : fs::directory_iterator(SecurityLayout{dir}.identities(), error))
    if (entry.is_directory()) names.push_back(entry.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

LabFiles check_lab_files(const fs::path& dir_given) {
  const fs::path dir = fs::absolute(dir_given).lexically_normal();
  if (!fs::is_directory(dir))
    throw SecurityError(dir, fs::exists(dir) ? "not a directory"
                                             : "no such directory (make it with `maglev-security "
                                               "init DIR --scenario FILE`)");
  const SecurityLayout layout{dir};
  const TimePoint now = now_utc();
  const fs::path ca_file = layout.ca_certificate();
  const ossl::Certificate ca = pki::read_certificate(ca_file);
  pki::check_ca(ca.get(), ca_file);
  check_algorithm(ca.get(), ca_file);
  LabFiles lab{ca_file, layout.governance_p7s(), pki::subject_text(ca.get()),
               pki::subject_unit(ca.get()), pki::certificate_validity(ca.get())};
  check_dates(ca_file, "the lab CA", lab.ca_validity, now);

  const std::string governance =
      pki::smime_verified_content(layout.governance_p7s(), ca.get(), ca_file);
  tinyxml2::XMLDocument document;
  const tinyxml2::XMLElement* root = nullptr;
  if (document.Parse(governance.data(), governance.size()) == tinyxml2::XML_SUCCESS)
    root = document.RootElement();
  if (root == nullptr || std::string_view(root->Name()) != "dds" ||
      child(root, "domain_access_rules") == nullptr)
    throw SecurityError(layout.governance_p7s(),
                        "its signed content is not a governance document "
                        "(<dds><domain_access_rules>)");
  check_copy(layout.governance_xml(), governance, layout.governance_p7s());
  return lab;
}

SecurityFiles check_security_files(const fs::path& dir_given, std::string_view participant_name) {
  const LabFiles lab = check_lab_files(dir_given);
  const SecurityLayout layout{lab.ca_certificate.parent_path()};
  const std::string name(participant_name);
  if (!is_valid_name(name) || !fs::is_directory(layout.identity(name)))
    throw SecurityError(layout.identity(name),
                        "no identity '" + name + "' in " + layout.dir.string() +
                            " (it has: " + joined(identity_names(layout.dir)) + ")");
  const TimePoint now = now_utc();
  const ossl::Certificate ca = pki::read_certificate(lab.ca_certificate);

  SecurityFiles files;
  files.name = name;
  files.ca_certificate = lab.ca_certificate;
  files.governance = lab.governance;
  files.certificate = layout.certificate(name);
  files.private_key = layout.private_key(name);
  files.permissions = layout.permissions_p7s(name);

  const ossl::Certificate certificate = pki::read_certificate(files.certificate);
  check_algorithm(certificate.get(), files.certificate);
  if (const auto why = pki::not_issued_by(certificate.get(), ca.get()))
    throw SecurityError(files.certificate, "not issued by the lab CA " +
                                               lab.ca_certificate.string() + " (" + *why + ")");
  files.certificate_validity = pki::certificate_validity(certificate.get());
  check_dates(files.certificate, "the certificate", files.certificate_validity, now);
  const ossl::Key key = pki::read_private_key(files.private_key);
  if (!pki::key_matches(certificate.get(), key.get()))
    throw SecurityError(files.private_key, "is not the key of the certificate " +
                                               files.certificate.string() +
                                               " (the key of another identity?)");
  files.subject = pki::subject_text(certificate.get());

  const std::string permissions =
      pki::smime_verified_content(files.permissions, ca.get(), lab.ca_certificate);
  const std::vector<Grant> grants = parse_grants(permissions, files.permissions);
  const auto grant = std::find_if(grants.begin(), grants.end(), [&](const Grant& g) {
    return same_subject(g.subject, files.subject);
  });
  if (grant == grants.end()) {
    std::vector<std::string> subjects;
    for (const auto& g : grants) subjects.push_back(g.subject);
    throw SecurityError(files.permissions, "grants " + joined(subjects) + ", not " + files.subject +
                                               " (the subject of " + files.certificate.string() +
                                               ")");
  }
  files.permissions_validity = {grant_time(grant->not_before, "not_before", files.permissions),
                                grant_time(grant->not_after, "not_after", files.permissions)};
  check_dates(files.permissions, "the permissions grant for " + files.subject,
              files.permissions_validity, now);
  check_copy(layout.permissions_xml(name), permissions, files.permissions);
  return files;
}

}  // namespace maglev::security
