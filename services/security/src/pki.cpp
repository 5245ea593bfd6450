#include "pki.hpp"

#include <openssl/asn1.h>
#include <openssl/bn.h>
#include <openssl/pem.h>
#include <openssl/rand.h>

#include <array>
#include <climits>
#include <ctime>
#include <stdexcept>

#include "files.hpp"
#include "maglev/security/security_error.hpp"

namespace maglev::security::pki {
namespace {

std::runtime_error failure(const std::string& what) {
  return std::runtime_error("OpenSSL: cannot " + what + ": " + ossl::take_errors());
}

std::time_t to_time_t(TimePoint t) {
  return static_cast<std::time_t>(t.time_since_epoch().count());
}

TimePoint from_asn1(const ASN1_TIME* time) {
  std::tm tm{};
  if (ASN1_TIME_to_tm(time, &tm) != 1) throw failure("read a certificate time");
  return TimePoint(std::chrono::seconds(timegm(&tm)));
}

void add_extension(X509* certificate, X509V3_CTX& context, int nid, const char* value) {
  ossl::Extension extension(X509V3_EXT_conf_nid(nullptr, &context, nid, value));
  if (!extension || X509_add_ext(certificate, extension.get(), -1) != 1)
    throw failure(std::string("add the certificate extension ") + OBJ_nid2sn(nid) + "=" + value);
}

// A random positive 127-bit serial number (RFC 5280: unique per CA, at most 20 octets).
ossl::Integer random_serial() {
  std::array<unsigned char, 16> bytes{};
  if (RAND_bytes(bytes.data(), static_cast<int>(bytes.size())) != 1)
    throw failure("draw a serial number");
  bytes[0] = static_cast<unsigned char>((bytes[0] & 0x7f) | 0x40);
  ossl::BigNumber number(BN_bin2bn(bytes.data(), static_cast<int>(bytes.size()), nullptr));
  if (!number) throw failure("make a serial number");
  ossl::Integer serial(BN_to_ASN1_INTEGER(number.get(), nullptr));
  if (!serial) throw failure("make a serial number");
  return serial;
}

// OpenSSL may ask for a passphrase on the terminal without a callback; there is none.
int no_passphrase(char*, int, int, void*) {
  return 0;
}

std::string read_all(BIO* bio) {
  std::string text;
  std::array<char, 4096> buffer{};
  for (int n; (n = BIO_read(bio, buffer.data(), static_cast<int>(buffer.size()))) > 0;)
    text.append(buffer.data(), static_cast<std::size_t>(n));
  return text;
}

std::string without_carriage_returns(std::string text) {
  std::erase(text, '\r');
  return text;
}

std::string signer_subjects(PKCS7* p7) {
  STACK_OF(X509)* signers = PKCS7_get0_signers(p7, nullptr, 0);
  if (signers == nullptr) {
    ossl::take_errors();
    return "an unknown signer";
  }
  std::string text;
  for (int i = 0; i < sk_X509_num(signers); ++i) {
    if (!text.empty()) text += ", ";
    text += subject_text(sk_X509_value(signers, i));
  }
  sk_X509_free(signers);  // the certificates belong to p7
  return text;
}

}  // namespace

ossl::Key generate_key() {
  ossl::Key key(EVP_EC_gen("P-256"));
  if (!key) throw failure("generate an EC P-256 key");
  return key;
}

ossl::Certificate issue_certificate(const DistinguishedName& subject, EVP_PKEY* subject_key,
                                    X509* issuer, EVP_PKEY* issuer_key, const Validity& validity) {
  ossl::Certificate certificate(X509_new());
  if (!certificate) throw failure("allocate a certificate");
  X509* const c = certificate.get();
  const bool is_ca = issuer == nullptr;
  ossl::Name name(X509_NAME_new());
  const auto add_entry = [&](const char* field, const std::string& value) {
    if (X509_NAME_add_entry_by_txt(name.get(), field, MBSTRING_UTF8,
                                   reinterpret_cast<const unsigned char*>(value.c_str()), -1, -1,
                                   0) != 1)
      throw failure(std::string("set the subject ") + field + "=" + value);
  };
  // O, OU, CN: printed in RFC 2253 as CN=…,OU=…,O=… (subject.hpp).
  add_entry("O", subject.organization);
  add_entry("OU", subject.unit);
  add_entry("CN", subject.common_name);
  if (X509_set_version(c, X509_VERSION_3) != 1 ||
      X509_set_serialNumber(c, random_serial().get()) != 1 ||
      ASN1_TIME_set(X509_getm_notBefore(c), to_time_t(validity.not_before)) == nullptr ||
      ASN1_TIME_set(X509_getm_notAfter(c), to_time_t(validity.not_after)) == nullptr ||
      X509_set_subject_name(c, name.get()) != 1 ||
      X509_set_issuer_name(c, is_ca ? name.get() : X509_get_subject_name(issuer)) != 1 ||
      X509_set_pubkey(c, subject_key) != 1)
    throw failure("fill in the certificate of " + rfc2253(subject));
  X509V3_CTX context;
  X509V3_set_ctx_nodb(&context);
  X509V3_set_ctx(&context, is_ca ? c : issuer, c, nullptr, nullptr, 0);
  if (is_ca) {
    add_extension(c, context, NID_basic_constraints, "critical,CA:TRUE");
    add_extension(c, context, NID_key_usage, "critical,digitalSignature,keyCertSign,cRLSign");
  } else {
    add_extension(c, context, NID_basic_constraints, "critical,CA:FALSE");
    add_extension(c, context, NID_key_usage, "critical,digitalSignature,keyAgreement");
  }
  add_extension(c, context, NID_subject_key_identifier, "hash");
  add_extension(c, context, NID_authority_key_identifier, "keyid:always");
  if (X509_sign(c, is_ca ? subject_key : issuer_key, EVP_sha256()) <= 0)
    throw failure("sign the certificate of " + rfc2253(subject));
  return certificate;
}

std::string to_pem(X509* certificate) {
  const ossl::Bio out = ossl::memory_writer();
  if (PEM_write_bio_X509(out.get(), certificate) != 1) throw failure("write a certificate");
  return ossl::contents(out.get());
}

std::string to_pem(EVP_PKEY* private_key) {
  const ossl::Bio out = ossl::memory_writer();
  if (PEM_write_bio_PrivateKey(out.get(), private_key, nullptr, nullptr, 0, nullptr, nullptr) != 1)
    throw failure("write a private key");
  return ossl::contents(out.get());
}

ossl::Certificate read_certificate(const std::filesystem::path& file) {
  const std::string text = read_file(file);
  const ossl::Bio in = ossl::memory_reader(text);
  ossl::Certificate certificate(PEM_read_bio_X509(in.get(), nullptr, no_passphrase, nullptr));
  if (!certificate)
    throw SecurityError(file, "not a PEM certificate (" + ossl::take_errors() + ")");
  return certificate;
}

ossl::Key read_private_key(const std::filesystem::path& file) {
  const std::string text = read_file(file);
  const ossl::Bio in = ossl::memory_reader(text);
  ossl::Key key(PEM_read_bio_PrivateKey(in.get(), nullptr, no_passphrase, nullptr));
  if (!key)
    throw SecurityError(file, "not an unencrypted PEM private key (" + ossl::take_errors() + ")");
  return key;
}

std::string subject_text(X509* certificate) {
  const ossl::Bio out = ossl::memory_writer();
  // Fast DDS 2.9.1 PKIDH: X509_NAME_print_ex(…, 0, XN_FLAG_RFC2253 & ~ASN1_STRFLGS_ESC_MSB).
  if (X509_NAME_print_ex(out.get(), X509_get_subject_name(certificate), 0,
                         XN_FLAG_RFC2253 & ~ASN1_STRFLGS_ESC_MSB) < 0)
    throw failure("print a certificate subject");
  return ossl::contents(out.get());
}

std::string subject_unit(X509* certificate) {
  X509_NAME* name = X509_get_subject_name(certificate);
  const int index = X509_NAME_get_index_by_NID(name, NID_organizationalUnitName, -1);
  if (index < 0) return "";
  const ASN1_STRING* data = X509_NAME_ENTRY_get_data(X509_NAME_get_entry(name, index));
  return std::string(reinterpret_cast<const char*>(ASN1_STRING_get0_data(data)),
                     static_cast<std::size_t>(ASN1_STRING_length(data)));
}

Validity certificate_validity(X509* certificate) {
  return {from_asn1(X509_get0_notBefore(certificate)), from_asn1(X509_get0_notAfter(certificate))};
}

void check_ca(X509* ca, const std::filesystem::path& file) {
  if (X509_check_ca(ca) != 1)
    throw SecurityError(file,
                        "not a CA certificate: it needs basicConstraints=critical,CA:TRUE "
                        "(OpenSSL 3 rejects certificates it issued otherwise)");
  const std::uint32_t usage = X509_get_key_usage(ca);
  if (usage == UINT32_MAX || (usage & KU_KEY_CERT_SIGN) == 0)
    throw SecurityError(file, "not a CA certificate: its keyUsage lacks keyCertSign");
  if ((usage & KU_DIGITAL_SIGNATURE) == 0)
    throw SecurityError(file,
                        "its keyUsage lacks digitalSignature: it cannot sign the governance "
                        "and permissions documents");
  if (X509_check_issued(ca, ca) != X509_V_OK || X509_verify(ca, X509_get0_pubkey(ca)) != 1) {
    ossl::take_errors();
    throw SecurityError(file, "not a self-signed CA certificate (or its signature is damaged)");
  }
}

std::optional<std::string> not_issued_by(X509* certificate, X509* ca) {
  const ossl::Store store(X509_STORE_new());
  const ossl::StoreContext context(X509_STORE_CTX_new());
  if (!store || !context || X509_STORE_add_cert(store.get(), ca) != 1 ||
      X509_STORE_CTX_init(context.get(), store.get(), certificate, nullptr) != 1)
    throw failure("set up a certificate verification");
  // Dates are checked (and reported with their values) by the caller.
  X509_STORE_CTX_set_flags(context.get(), X509_V_FLAG_X509_STRICT | X509_V_FLAG_NO_CHECK_TIME |
                                              X509_V_FLAG_CHECK_SS_SIGNATURE);
  if (X509_verify_cert(context.get()) == 1) return std::nullopt;
  ossl::take_errors();
  return std::string(X509_verify_cert_error_string(X509_STORE_CTX_get_error(context.get())));
}

bool key_matches(X509* certificate, EVP_PKEY* key) {
  const bool matches = X509_check_private_key(certificate, key) == 1;
  ossl::take_errors();
  return matches;
}

std::string unsupported_signature_algorithm(X509* certificate) {
  const int nid = X509_get_signature_nid(certificate);
  if (nid == NID_ecdsa_with_SHA256 || nid == NID_sha256WithRSAEncryption) return "";
  return nid == NID_undef ? "unknown" : OBJ_nid2ln(nid);
}

std::string smime_sign(const std::string& content, X509* signer, EVP_PKEY* key) {
  const int flags = PKCS7_DETACHED | PKCS7_TEXT | PKCS7_STREAM;
  const ossl::Bio data = ossl::memory_reader(content);
  const ossl::Pkcs7 p7(PKCS7_sign(signer, key, nullptr, data.get(), flags));
  if (!p7) throw failure("sign a document (S/MIME)");
  const ossl::Bio out = ossl::memory_writer();
  if (SMIME_write_PKCS7(out.get(), p7.get(), data.get(), flags) != 1)
    throw failure("write an S/MIME document");
  return ossl::contents(out.get());
}

std::string smime_verified_content(const std::filesystem::path& file, X509* ca,
                                   const std::filesystem::path& ca_file) {
  const std::string text = read_file(file);
  const ossl::Bio in = ossl::memory_reader(text);
  BIO* detached = nullptr;
  const ossl::Pkcs7 p7(SMIME_read_PKCS7(in.get(), &detached));
  const ossl::Bio content_part(detached);
  if (!p7)
    throw SecurityError(file, "not a readable S/MIME signed document: damaged or altered (" +
                                  ossl::take_errors() + ")");
  if (!content_part)
    throw SecurityError(file, "not a detached (multipart/signed) S/MIME signature");
  const std::string signed_part = read_all(content_part.get());
  // First the signature against the content alone, so that an altered file and a file signed
  // by someone else get different messages.
  {
    const ossl::Store no_ca(X509_STORE_new());
    const ossl::Bio data = ossl::memory_reader(signed_part);
    const ossl::Bio out = ossl::memory_writer();
    if (PKCS7_verify(p7.get(), nullptr, no_ca.get(), data.get(), out.get(),
                     PKCS7_TEXT | PKCS7_NOVERIFY) != 1)
      throw SecurityError(file,
                          "its signature does not match its content: the file was altered "
                          "after signing (" +
                              ossl::take_errors() + ")");
  }
  const ossl::Store store(X509_STORE_new());
  if (!store || X509_STORE_add_cert(store.get(), ca) != 1) throw failure("set up a CA store");
  const ossl::Bio data = ossl::memory_reader(signed_part);
  const ossl::Bio out = ossl::memory_writer();
  if (PKCS7_verify(p7.get(), nullptr, store.get(), data.get(), out.get(), PKCS7_TEXT) != 1) {
    const std::string errors = ossl::take_errors();
    throw SecurityError(file, "not signed by the lab CA " + ca_file.string() + " (signed by " +
                                  signer_subjects(p7.get()) + ": " + errors + ")");
  }
  return without_carriage_returns(ossl::contents(out.get()));
}

}  // namespace maglev::security::pki
