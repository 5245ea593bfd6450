#pragma once
// The X.509 subject of an identity and the text form Fast DDS 2.9.1 compares.
//
// Fast DDS matches a permissions grant's <subject_name> against the certificate subject
// printed as RFC 2253 (X509_NAME_print_ex with XN_FLAG_RFC2253: the last RDN first), comparing
// the comma-separated parts in order with the spaces around them trimmed. Certificates are
// made with the RDNs O, OU, CN in that order, so the subject text is
//   CN=<name>,OU=<lab>,O=maglev
// Names and labels are restricted to [A-Za-z0-9_.-] so that no RFC 2253 escaping (which the
// comparison does not understand) is ever needed.

#include <string>
#include <string_view>

namespace maglev::security {

inline constexpr const char* kOrganization = "maglev";
inline constexpr const char* kCaCommonName = "maglev-lab-ca";

struct DistinguishedName {
  std::string common_name;  // the participant (identity) name
  std::string unit;         // the lab label: the scenario name or --lab
  std::string organization = kOrganization;
};

// "CN=<common_name>,OU=<unit>,O=<organization>".
std::string rfc2253(const DistinguishedName& name);

// Whether `text` may be a name or label: non-empty, at most 64 characters of [A-Za-z0-9_.-].
bool is_valid_name(std::string_view text);

// The comparison Fast DDS 2.9.1 applies (rfc2253_string_compare): the same parts in the same
// order, spaces around each part ignored.
bool same_subject(std::string_view a, std::string_view b);

}  // namespace maglev::security
