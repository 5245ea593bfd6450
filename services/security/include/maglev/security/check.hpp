#pragma once
// Checking a lab's security files before a participant uses them. Fails closed: the first
// problem throws SecurityError naming the file and what is wrong — missing, unreadable or
// unparsable, a CA that is not a CA, a certificate not issued by the CA, not yet valid or
// expired (with the dates), a key that does not match its certificate, a governance or
// permissions signature that does not match its content (tampered) or is not the CA's, a
// permissions subject other than the certificate's, a permissions grant out of its validity,
// an identity the directory does not have (with the names it has).

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "maglev/security/validity.hpp"

namespace maglev::security {

// What every identity of a lab shares: the CA and the governance.
struct LabFiles {
  std::filesystem::path ca_certificate;  // absolute
  std::filesystem::path governance;      // governance.p7s, absolute
  std::string ca_subject;                // RFC 2253
  std::string lab;                       // the CA's OU
  Validity ca_validity;
};

// One participant's checked files, absolute paths (what fastdds_properties.hpp turns into the
// participant's dds.sec.* properties).
struct SecurityFiles {
  std::string name;
  std::string subject;  // RFC 2253, equal to the permissions grant's subject
  std::filesystem::path ca_certificate;
  std::filesystem::path governance;   // governance.p7s
  std::filesystem::path certificate;  // identities/NAME/cert.pem
  std::filesystem::path private_key;  // identities/NAME/key.pem
  std::filesystem::path permissions;  // identities/NAME/permissions.p7s
  Validity certificate_validity;
  Validity permissions_validity;
};

LabFiles check_lab_files(const std::filesystem::path& dir);

SecurityFiles check_security_files(const std::filesystem::path& dir,
                                   std::string_view participant_name);

// The identities DIR holds (the folders of DIR/identities), sorted. Empty when it has none.
std::vector<std::string> identity_names(const std::filesystem::path& dir);

}  // namespace maglev::security
