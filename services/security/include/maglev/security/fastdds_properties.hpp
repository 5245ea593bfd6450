#pragma once
// The DomainParticipantQos properties that turn on Fast DDS 2.9.1's builtin security plugins
// (PKI-DH authentication, Access-Permissions, AES-GCM-GMAC) with a participant's checked
// files. The runtime adds each pair to DomainParticipantQos::properties().

#include <string>
#include <utility>
#include <vector>

#include "maglev/security/check.hpp"

namespace maglev::security {

// dds.sec.auth.plugin = builtin.PKI-DH, its identity_ca, identity_certificate and private_key;
// dds.sec.access.plugin = builtin.Access-Permissions, its permissions_ca, governance and
// permissions; dds.sec.crypto.plugin = builtin.AES-GCM-GMAC. Files as file:// URIs of the
// absolute paths (Fast DDS takes everything after "file://" as the path).
std::vector<std::pair<std::string, std::string>> fastdds_security_properties(
    const SecurityFiles& files);

}  // namespace maglev::security
