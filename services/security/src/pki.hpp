#pragma once
// The lab's public-key infrastructure on the OpenSSL 3 C API (private to the library): EC
// P-256 keys, X.509 v3 certificates signed with ECDSA-SHA256, S/MIME signatures of the
// documents, and the checks that read them back.

#include <filesystem>
#include <optional>
#include <string>

#include "maglev/security/subject.hpp"
#include "maglev/security/validity.hpp"
#include "openssl.hpp"

namespace maglev::security::pki {

ossl::Key generate_key();

// A certificate for `subject_key`, issued by `issuer` with `issuer_key`; a self-signed CA
// when issuer is null (basicConstraints=critical,CA:TRUE and keyUsage=critical,
// digitalSignature,keyCertSign,cRLSign: OpenSSL 3 rejects a CA without them, and the CA signs
// the documents itself). Others: CA:FALSE, keyUsage=critical,digitalSignature,keyAgreement.
ossl::Certificate issue_certificate(const DistinguishedName& subject, EVP_PKEY* subject_key,
                                    X509* issuer, EVP_PKEY* issuer_key, const Validity& validity);

std::string to_pem(X509* certificate);
std::string to_pem(EVP_PKEY* private_key);  // PKCS#8, unencrypted (the file is 0600)

// Read and parse; SecurityError(file, …) when missing, unreadable or not PEM.
ossl::Certificate read_certificate(const std::filesystem::path& file);
ossl::Key read_private_key(const std::filesystem::path& file);

std::string subject_text(X509* certificate);  // RFC 2253, exactly as Fast DDS prints it
std::string subject_unit(X509* certificate);  // its OU ("" when none)
Validity certificate_validity(X509* certificate);

// SecurityError(file, …) unless `ca` is a self-signed CA certificate that can sign
// certificates and documents.
void check_ca(X509* ca, const std::filesystem::path& file);

// Why `certificate` is not issued by `ca` (signature, chain; validity dates ignored), or
// nullopt when it is.
std::optional<std::string> not_issued_by(X509* certificate, X509* ca);

// Whether `key` is the private key of `certificate`'s public key.
bool key_matches(X509* certificate, EVP_PKEY* key);

// Whether Fast DDS 2.9.1 accepts the certificate's signature algorithm ("" when it does,
// else the algorithm's name).
std::string unsupported_signature_algorithm(X509* certificate);

// S/MIME (multipart/signed, detached, text) signature of `content` by `signer`, the form
// Fast DDS reads with SMIME_read_PKCS7 and verifies with PKCS7_TEXT.
std::string smime_sign(const std::string& content, X509* signer, EVP_PKEY* key);

// The signed content of the S/MIME file (its text/plain header removed, CRLF as LF), once
// its signature is verified to match it and to be the CA's. SecurityError(file, …) when it
// is not S/MIME, when the content was altered (tampered) or when another signed it.
std::string smime_verified_content(const std::filesystem::path& file, X509* ca,
                                   const std::filesystem::path& ca_file);

}  // namespace maglev::security::pki
