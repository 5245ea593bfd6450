#pragma once
// The DDS-Security XML documents (OMG DDS-Security 1.1, as Fast DDS 2.9.1's parsers read them)
// rendered from the access policy. Pure text; signing is init.hpp's business.

#include <string>
#include <string_view>

#include "maglev/security/access_policy.hpp"
#include "maglev/security/validity.hpp"

namespace maglev::security {

enum class ProtectionKind { kNone, kSign, kEncrypt };

std::string_view to_string(ProtectionKind kind);  // "NONE", "SIGN", "ENCRYPT"

struct GovernanceOptions {
  // Whole-message protection on top of the per-topic one (docs/benchmarks.md: its cost).
  ProtectionKind rtps_protection = ProtectionKind::kNone;
  // The submessage (metadata) protection of the encrypted topics, whose data are encrypted
  // in any case (docs/benchmarks.md: what each costs).
  ProtectionKind encrypted_topic_metadata = ProtectionKind::kEncrypt;
};

// Every domain (0..232: a run's domain can be overridden on the command line); unauthenticated
// participants refused, join access control on, discovery and liveliness ENCRYPT, the
// policy's topic rules in order.
std::string governance_xml(const AccessPolicy& policy, const GovernanceOptions& options = {});

// One grant for `subject` (subject.hpp), valid over `validity`: one allow rule with the
// identity's publish and subscribe topics in the run partitions, default DENY.
std::string permissions_xml(const IdentityRules& rules, std::string_view subject,
                            const Validity& validity);

}  // namespace maglev::security
