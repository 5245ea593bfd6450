#pragma once
// Where the security files of a lab live (the runtime reads this layout):
//
//   DIR/ca.cert.pem                 the lab CA (identity CA and permissions CA)
//   DIR/ca.key.pem                  its key: keep it offline, it signs everything below
//   DIR/governance.xml              the governance document ...
//   DIR/governance.p7s              ... S/MIME signed by the CA (what participants load)
//   DIR/identities/NAME/cert.pem    NAME's certificate, issued by the CA
//   DIR/identities/NAME/key.pem     its private key (mode 0600)
//   DIR/identities/NAME/permissions.xml, permissions.p7s   NAME's signed permissions

#include <filesystem>
#include <string>
#include <string_view>

namespace maglev::security {

struct SecurityLayout {
  std::filesystem::path dir;

  std::filesystem::path ca_certificate() const { return dir / "ca.cert.pem"; }
  std::filesystem::path ca_key() const { return dir / "ca.key.pem"; }
  std::filesystem::path governance_xml() const { return dir / "governance.xml"; }
  std::filesystem::path governance_p7s() const { return dir / "governance.p7s"; }
  std::filesystem::path identities() const { return dir / "identities"; }
  std::filesystem::path identity(std::string_view name) const {
    return identities() / std::string(name);
  }
  std::filesystem::path certificate(std::string_view name) const {
    return identity(name) / "cert.pem";
  }
  std::filesystem::path private_key(std::string_view name) const {
    return identity(name) / "key.pem";
  }
  std::filesystem::path permissions_xml(std::string_view name) const {
    return identity(name) / "permissions.xml";
  }
  std::filesystem::path permissions_p7s(std::string_view name) const {
    return identity(name) / "permissions.p7s";
  }
};

}  // namespace maglev::security
