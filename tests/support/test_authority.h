// A test process's own operator: one Ed25519 key, made on first use, that
// enrolls the robots and bridges the test plays or starts, in memory
// (Identity) or as credential directories (for the real binaries).
#ifndef SWARMPROOF_TESTS_SUPPORT_TEST_AUTHORITY_H_
#define SWARMPROOF_TESTS_SUPPORT_TEST_AUTHORITY_H_

#include <unistd.h>

#include <filesystem>
#include <string>

#include "platform/credentials.h"
#include "platform/keys.h"
#include "tests/support/must.h"
#include "trust/credential.h"

namespace swarmproof::test_support {

class TestAuthority {
 public:
  static TestAuthority& Get() {
    static TestAuthority authority;
    return authority;
  }

  const Ed25519PrivateKey& key() const { return key_; }
  Ed25519PublicKey public_key() const { return Must(Ed25519PublicKeyOf(key_)); }

  // Serials: robots get their id, bridges 1000 + k, anything else 2000 + k.
  Identity Enroll(Role role, uint32_t id, uint64_t serial) const {
    Identity identity;
    identity.signing_key = Must(GenerateEd25519Key());
    identity.agreement_key = Must(GenerateX25519Key());
    Credential c;
    c.role = role;
    c.id = id;
    c.serial = serial;
    c.signing_key = Must(Ed25519PublicKeyOf(identity.signing_key));
    c.agreement_key = Must(X25519PublicKeyOf(identity.agreement_key));
    const uint64_t now = UnixNowMs();
    c.not_before_ms = now - 60'000;
    c.not_after_ms = now + 86'400'000;
    identity.credential = Must(IssueCredential(c, key_));
    return identity;
  }
  Identity Robot(uint32_t id) const { return Enroll(Role::kRobot, id, id); }

  // A credential directory for a bridge (made once per process).
  const std::string& BridgeDir() {
    if (bridge_dir_.empty()) bridge_dir_ = EnrollDir(Role::kBridge, 0, 1000, "bridge");
    return bridge_dir_;
  }
  // A credential directory for robot `id` (a new one each call).
  std::string RobotDir(uint32_t id) { return EnrollDir(Role::kRobot, id, id, "robot-" + std::to_string(id) + "-" + std::to_string(++made_)); }
  // The operator's public key file.
  const std::string& PublicKeyPath() const { return public_path_; }

 private:
  TestAuthority() : key_(Must(GenerateEd25519Key())) {
    root_ = (std::filesystem::temp_directory_path() / ("swarmproof-authority-" + std::to_string(::getpid()))).string();
    std::filesystem::create_directories(root_);
    public_path_ = root_ + "/operator.pub";
    (void)WritePublicKeyPem(public_path_, public_key());
  }
  ~TestAuthority() {
    std::error_code ec;
    std::filesystem::remove_all(root_, ec);  // ours: made in the constructor
  }

  std::string EnrollDir(Role role, uint32_t id, uint64_t serial, const std::string& name) {
    const std::string dir = root_ + "/" + name;
    const uint64_t now = UnixNowMs();
    Must(swarmproof::Enroll(dir, EnrollRequest{role, id, serial, now - 60'000, now + 86'400'000}, key_));
    return dir;
  }

  Ed25519PrivateKey key_;
  std::string root_;
  std::string public_path_;
  std::string bridge_dir_;
  int made_ = 0;
};

}  // namespace swarmproof::test_support

#endif  // SWARMPROOF_TESTS_SUPPORT_TEST_AUTHORITY_H_
