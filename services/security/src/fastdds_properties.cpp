#include "maglev/security/fastdds_properties.hpp"

namespace maglev::security {
namespace {

std::string file_uri(const std::filesystem::path& file) {
  return "file://" + std::filesystem::absolute(file).lexically_normal().string();
}

}  // namespace

std::vector<std::pair<std::string, std::string>> fastdds_security_properties(
    const SecurityFiles& files) {
  const std::string auth = "dds.sec.auth.builtin.PKI-DH.";
  const std::string access = "dds.sec.access.builtin.Access-Permissions.";
  return {
      {"dds.sec.auth.plugin", "builtin.PKI-DH"},
      {auth + "identity_ca", file_uri(files.ca_certificate)},
      {auth + "identity_certificate", file_uri(files.certificate)},
      {auth + "private_key", file_uri(files.private_key)},
      {"dds.sec.access.plugin", "builtin.Access-Permissions"},
      {access + "permissions_ca", file_uri(files.ca_certificate)},
      {access + "governance", file_uri(files.governance)},
      {access + "permissions", file_uri(files.permissions)},
      {"dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC"},
  };
}

}  // namespace maglev::security
