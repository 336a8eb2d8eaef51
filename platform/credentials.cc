#include "platform/credentials.h"

#include <openssl/rand.h>
#include <sys/stat.h>

#include <algorithm>
#include <chrono>
#include <filesystem>

#include "platform/file_io.h"
#include "platform/keys.h"
#include "trust/seal.h"

namespace swarmproof {
namespace {

constexpr const char* kFiles[] = {"credential", "signing.key", "agreement.key", "operator.pub"};

std::string In(const std::string& dir, const char* name) { return dir + "/" + name; }

}  // namespace

uint64_t UnixNowMs() {
  return static_cast<uint64_t>(
      std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::system_clock::now().time_since_epoch()).count());
}

uint64_t NewSession() {
  uint16_t random = 0;
  if (RAND_bytes(reinterpret_cast<unsigned char*>(&random), sizeof random) != 1) random = 0;
  return SessionOf(UnixNowMs(), random);
}

Result<Credential> Enroll(const std::string& dir, const EnrollRequest& request, const Ed25519PrivateKey& operator_key) {
  std::error_code ec;
  for (const char* f : kFiles) {
    if (std::filesystem::exists(In(dir, f), ec)) {
      return Error::InvalidArgument(In(dir, f) + " already exists: enrolling never overwrites a credential");
    }
  }
  std::filesystem::create_directories(dir, ec);
  if (ec) return Error::IoError(dir + ": cannot create the directory: " + ec.message());
  ::chmod(dir.c_str(), 0700);
  auto minted = MintIdentity(request, operator_key);
  if (!minted.ok()) return minted.failure();
  auto operator_public = Ed25519PublicKeyOf(operator_key);
  if (!operator_public.ok()) return operator_public.failure();
  // Keys first, the credential last: a directory with a credential is whole.
  for (Status s : {WritePrivateKeyPem(In(dir, "signing.key"), minted->signing_key),
                   WriteX25519PrivateKeyPem(In(dir, "agreement.key"), minted->agreement_key),
                   WritePublicKeyPem(In(dir, "operator.pub"), *operator_public),
                   WriteFileAtomic(In(dir, "credential"), EncodeCredential(minted->credential))}) {
    if (!s.ok()) return s.failure().Wrapped(dir + ": ");
  }
  return minted->credential;
}

Result<Identity> MintIdentity(const EnrollRequest& request, const Ed25519PrivateKey& operator_key) {
  auto signing = GenerateEd25519Key();
  auto agreement = GenerateX25519Key();
  if (!signing.ok()) return signing.failure();
  if (!agreement.ok()) return agreement.failure();
  Credential c;
  c.role = request.role;
  c.id = request.id;
  c.serial = request.serial;
  c.signing_key = *Ed25519PublicKeyOf(*signing);
  c.agreement_key = *X25519PublicKeyOf(*agreement);
  c.not_before_ms = request.not_before_ms;
  c.not_after_ms = request.not_after_ms;
  auto issued = IssueCredential(c, operator_key);
  if (!issued.ok()) return issued.failure();
  return Identity{std::move(issued).value(), *signing, *agreement};
}

Result<std::vector<Credential>> LoadRoster(const std::string& dir, const Ed25519PublicKey& operator_key,
                                           uint64_t now_unix_ms) {
  std::error_code ec;
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(dir, ec)) {
    const auto file = entry.path() / "credential";
    if (entry.is_directory(ec) && std::filesystem::is_regular_file(file, ec)) files.push_back(file);
  }
  if (ec) return Error::InvalidArgument("roster " + dir + ": " + ec.message());
  if (files.empty()) return Error::InvalidArgument("roster " + dir + ": no DIR/NAME/credential file in it");
  std::sort(files.begin(), files.end());
  std::vector<Credential> roster;
  for (const auto& file : files) {
    auto fail = [&](const std::string& why) { return Error::InvalidArgument("roster " + file.string() + ": " + why); };
    auto bytes = ReadFileBytes(file.string(), 4096);
    if (!bytes.ok()) return fail(bytes.error());
    auto credential = DecodeCredential(*bytes);
    if (!credential.ok()) return fail(credential.error());
    if (auto s = CheckCredential(*credential, operator_key, now_unix_ms); !s.ok()) return fail(s.error());
    roster.push_back(std::move(credential).value());
  }
  return roster;
}

Result<LoadedIdentity> LoadIdentity(const std::string& dir, uint64_t now_unix_ms, Role expected_role,
                                    std::optional<uint32_t> expected_id) {
  auto fail = [&](const std::string& why) { return Error::InvalidArgument("credential " + dir + ": " + why); };
  auto bytes = ReadFileBytes(In(dir, "credential"), 4096);
  if (!bytes.ok()) return fail(bytes.error() + " (make one with `swarmctl enroll`)");
  auto credential = DecodeCredential(*bytes);
  if (!credential.ok()) return fail(credential.error());
  auto operator_key = ReadPublicKeyPem(In(dir, "operator.pub"));
  if (!operator_key.ok()) return fail(operator_key.error());
  auto signing = ReadPrivateKeyPem(In(dir, "signing.key"));
  if (!signing.ok()) return fail(signing.error());
  auto agreement = ReadX25519PrivateKeyPem(In(dir, "agreement.key"));
  if (!agreement.ok()) return fail(agreement.error());
  if (auto s = CheckCredential(*credential, *operator_key, now_unix_ms); !s.ok()) return fail(s.error());
  if (credential->role != expected_role) {
    return fail("it is the credential of " + credential->Describe() + ", not of a " +
                std::string(RoleName(expected_role)));
  }
  if (expected_id && credential->id != *expected_id) {
    return fail("it is the credential of " + credential->Describe() + ", not of robot " + std::to_string(*expected_id));
  }
  LoadedIdentity out{Identity{*credential, *signing, *agreement}, *operator_key};
  if (auto s = CheckIdentity(out.identity); !s.ok()) return fail(s.error());
  return out;
}

}  // namespace swarmproof
