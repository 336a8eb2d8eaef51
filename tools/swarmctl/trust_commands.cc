// swarmctl enroll | revoke | credential show: the operator as the swarm's
// certificate authority (lib/trust, docs/security.md).
#include <openssl/rand.h>

#include <chrono>
#include <iostream>
#include <memory>
#include <thread>

#include <nlohmann/json.hpp>

#include "platform/credentials.h"
#include "platform/dds/contract.h"
#include "platform/dds/sealed_codec.h"
#include "platform/file_io.h"
#include "platform/keys.h"
#include "tools/swarmctl/commands.h"
#include "tools/swarmctl/mission_io.h"
#include "tools/swarmctl/network_options.h"

namespace swarmproof::swarmctl {
namespace {

constexpr uint64_t kDayMs = 86'400'000;

struct EnrollOptions {
  std::string key_path;
  std::string role = "robot";
  uint32_t id = 0;
  uint64_t serial = 0;
  double valid_days = 30;
  std::string out;
  bool json = false;
};

nlohmann::json CredentialJson(const Credential& c) {
  auto hex = [](std::span<const uint8_t> b) {
    static const char* digits = "0123456789abcdef";
    std::string s;
    for (uint8_t x : b) s += {digits[x >> 4], digits[x & 15]};
    return s;
  };
  return {{"role", RoleName(c.role)},
          {"id", c.id},
          {"serial", c.serial},
          {"signing_key", hex(c.signing_key)},
          {"agreement_key", hex(c.agreement_key)},
          {"not_before_ms", c.not_before_ms},
          {"not_after_ms", c.not_after_ms}};
}

int RunEnroll(const EnrollOptions& o) {
  const auto role = RoleFromName(o.role);
  if (!role) {
    PrintError("--role must be robot, bridge or observer, not \"" + o.role + "\"");
    return 2;
  }
  if (*role == Role::kRobot && o.id == 0) {
    PrintError("a robot's credential needs --id (1 or more)");
    return 2;
  }
  if (*role != Role::kRobot && o.id != 0) {
    PrintError("only robots have an --id");
    return 2;
  }
  if (!(o.valid_days > 0) || o.valid_days > 3650) {
    PrintError("--valid-days must be in (0, 3650]");
    return 2;
  }
  auto key = ReadPrivateKeyPem(o.key_path);
  if (!key.ok()) {
    PrintError(key.error());
    return 2;
  }
  uint64_t serial = o.serial;
  if (serial == 0) {
    // Random serials, as certificate authorities use, so that two operators'
    // shells (or two runs) do not hand out the same one.
    if (RAND_bytes(reinterpret_cast<unsigned char*>(&serial), sizeof serial) != 1) {
      PrintError("cannot draw a random serial");
      return 1;
    }
    serial = (serial >> 1) | 1;
  }
  const uint64_t now = UnixNowMs();
  EnrollRequest req{*role, o.id, serial, now - 60'000, now + static_cast<uint64_t>(o.valid_days * kDayMs)};
  auto c = Enroll(o.out, req, *key);
  if (!c.ok()) {
    PrintError(c.error());
    return 2;
  }
  if (o.json) {
    std::cout << CredentialJson(*c).dump() << "\n";
  } else {
    std::cout << "enrolled " << c->Describe() << " in " << o.out << " (valid " << o.valid_days
              << " days; private keys 0600)\n";
  }
  return 0;
}

struct ShowOptions {
  std::string dir;
};

int RunShow(const ShowOptions& o) {
  auto bytes = ReadFileBytes(o.dir + "/credential", 4096);
  if (!bytes.ok()) {
    PrintError(o.dir + "/credential: " + bytes.error());
    return 2;
  }
  auto c = DecodeCredential(*bytes);
  if (!c.ok()) {
    PrintError(o.dir + "/credential: " + c.error());
    return 2;
  }
  nlohmann::json j = CredentialJson(*c);
  auto op = ReadPublicKeyPem(o.dir + "/operator.pub");
  const Status valid = op.ok() ? CheckCredential(*c, *op, UnixNowMs()) : Status(op.failure());
  j["valid_now"] = valid.ok();
  if (!valid.ok()) j["why_not"] = valid.error();
  std::cout << j.dump(2) << "\n";
  return valid.ok() ? 0 : 1;
}

struct RevokeOptions {
  std::string key_path;
  std::vector<uint64_t> serials;
  uint64_t version = 1;
  NetworkOptions network;  // a captured robot is revoked on the swarm's LAN, not only on loopback
  int linger_ms = 3000;
};

int RunRevoke(const RevokeOptions& o) {
  auto key = ReadPrivateKeyPem(o.key_path);
  if (!key.ok()) {
    PrintError(key.error());
    return 2;
  }
  auto r = SignRevocation(o.version, o.serials, *key);
  if (!r.ok()) {
    PrintError(r.error());
    return 2;
  }
  auto domain = o.network.Open();
  if (!domain.ok()) {
    PrintError(domain.error());
    return 1;
  }
  auto topic = dds::Topic<swarmproof_wire_Revocation>::Create(domain->participant());
  if (!topic.ok()) {
    PrintError(topic.error());
    return 1;
  }
  auto writer = dds::ContractWriter(*topic);
  if (!writer.ok()) {
    PrintError(writer.error());
    return 1;
  }
  if (auto s = dds::WriteRevocation(*writer, *r); !s.ok()) {
    PrintError("cannot publish: " + s.error());
    return 1;
  }
  // Transient-local: robots republish it once they hold it, so it outlives us.
  std::this_thread::sleep_for(std::chrono::milliseconds(o.linger_ms));
  (void)dds_wait_for_acks(writer->handle(), DDS_MSECS(o.linger_ms));
  const uint32_t matched = writer->MatchedCount().ok() ? *writer->MatchedCount() : 0;
  std::cout << "revocation version " << o.version << " (" << o.serials.size() << " serial(s)) published to "
            << matched << " listener(s)\n";
  return 0;
}

}  // namespace

void RegisterTrustCommands(CLI::App& app) {
  auto eo = std::make_shared<EnrollOptions>();
  CLI::App* enroll = app.add_subcommand(
      "enroll",
      "Issue a credential (the operator as certificate authority): new Ed25519 and X25519 keys for one robot, the "
      "bridge or an observer, and the operator's signature binding them to its role and id; written to --out");
  enroll->add_option("--key", eo->key_path, "The operator's private key (PEM, from `swarmctl keygen`)")
      ->required()
      ->check(CLI::ExistingFile);
  enroll->add_option("--role", eo->role, "robot, bridge or observer")->capture_default_str();
  enroll->add_option("--id", eo->id, "The robot's id (robots only)");
  enroll->add_option("--serial", eo->serial, "Credential serial (default: random); revocations name it");
  enroll->add_option("--valid-days", eo->valid_days, "Validity from now, days")->capture_default_str();
  enroll->add_option("--out", eo->out, "Directory to write (created; refused if it holds a credential already)")
      ->required();
  enroll->add_flag("--json", eo->json, "Print the credential as JSON");
  OnRun(enroll, [eo] { return RunEnroll(*eo); });

  CLI::App* credential = app.add_subcommand("credential", "Inspect credentials");
  credential->require_subcommand(1);
  auto so = std::make_shared<ShowOptions>();
  CLI::App* show = credential->add_subcommand("show", "Print a credential directory's credential and whether it is valid now");
  show->add_option("DIR", so->dir, "Credential directory")->required();
  OnRun(show, [so] { return RunShow(*so); });

  auto ro = std::make_shared<RevokeOptions>();
  CLI::App* revoke = app.add_subcommand(
      "revoke", "Publish the operator's signed revocation list: robots drop every sample sealed by these serials");
  revoke->add_option("--key", ro->key_path, "The operator's private key (PEM)")->required()->check(CLI::ExistingFile);
  revoke->add_option("--serial", ro->serials, "Serial to revoke (repeat; the list is cumulative: give all of them)")
      ->required();
  revoke->add_option("--version", ro->version, "List version; robots keep the highest")->capture_default_str();
  ro->network.Add(revoke);
  revoke->add_option("--linger-ms", ro->linger_ms, "How long to stay for robots to get it")->capture_default_str();
  OnRun(revoke, [ro] { return RunRevoke(*ro); });
}

}  // namespace swarmproof::swarmctl
