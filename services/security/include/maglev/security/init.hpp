#pragma once
// Making a lab's security files (layout.hpp) from a scenario plan: the CA, one identity per
// participant (plus clock, recorder and observer), the signed governance and permissions.
// Everything with the OpenSSL 3 C API: EC P-256 keys, ECDSA-SHA256 certificates, S/MIME
// (detached, text) signatures by the CA.

#include <filesystem>
#include <string>
#include <vector>

#include "maglev/scenario/plan.hpp"
#include "maglev/security/documents.hpp"
#include "maglev/security/validity.hpp"

namespace maglev::security {

struct InitOptions {
  std::string lab;  // OU of every subject: the scenario's name or a lab label ([A-Za-z0-9_.-])
  ValidityRequest validity;  // of the CA, every certificate and every permissions grant
  bool overwrite = false;    // replace the files of an existing DIR (else refused)
  GovernanceOptions governance;
};

struct InitResult {
  std::vector<std::string> identities;  // in policy order
  Validity validity;
  std::string lab;
};

// Writes the whole layout under `dir` (created if needed). Throws SecurityError naming `dir`
// when it already holds security files and !overwrite, and for a bad name or label.
InitResult init_security(const std::filesystem::path& dir, const scenario::ScenarioPlan& plan,
                         const InitOptions& options);

struct UpdateOptions {
  ValidityRequest validity;  // of new certificates and of every re-issued permissions grant
  GovernanceOptions governance;
};

struct UpdateResult {
  std::vector<std::string> issued;   // new identities (new key and certificate)
  std::vector<std::string> kept;     // existing identities: same key and certificate
  std::vector<std::string> removed;  // identities no longer in the scenario
  Validity validity;
  std::string lab;  // the CA's (unchanged)
};

// For a changed scenario, reusing the CA in `dir`: re-signs the governance and every
// permissions document, issues identities for new participants, keeps the key and certificate
// of the others (when still the CA's and valid) and removes identities the scenario no longer
// has. Copies of a removed identity's files elsewhere stay valid until its permissions expire:
// only a new CA (init --force) revokes them.
UpdateResult update_security(const std::filesystem::path& dir, const scenario::ScenarioPlan& plan,
                             const UpdateOptions& options);

}  // namespace maglev::security
