// libFuzzer target: the trust boundary's parsers and checks (lib/trust,
// platform/dds/sealed_codec.h). The first byte picks what the rest is:
//   0  a credential (DecodeCredential, then CheckCredential)
//   1  a revocation list (DecodeRevocation, then a Keyring's Revoke)
//   2  a box's plaintext of each kind (Parse*Content)
//   3  a seal and a body from an outsider (CheckSigned, OpenBox)
//   4  a mutation (XOR) of a genuine sealed beacon and of a genuine box
// Invariants: nothing crashes; every refusal is one line; what decodes is
// exactly the encoding of what it decodes to; nothing the fuzzer makes up is
// believed (no credential or revocation passes the operator's signature, no
// seal opens), and every change to a genuine sealed sample is refused while
// the unchanged one is accepted once.
#include <algorithm>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "fixtures.h"
#include "fuzz_check.h"
#include "platform/dds/sealed_codec.h"
#include "trust/credential.h"
#include "trust/revocation.h"
#include "trust/seal.h"

namespace swarmproof::fuzz {
namespace {

constexpr uint32_t kDomain = 9;
constexpr uint64_t kNow = kFixtureNowMs;

const Identity& Robot1() { return FixtureRobot(1); }
const Identity& Robot2() { return FixtureRobot(2); }

Keyring Ring() {
  Keyring k(FixtureOperatorPublicKey(), kDomain, Robot2());
  (void)k.Admit(Robot1().credential, kNow);
  (void)k.Admit(Robot2().credential, kNow);
  return k;
}

template <typename Message>
void CheckContent(std::span<const uint8_t> input, Result<Message> parsed) {
  if (!parsed.ok()) return CheckRefusal(parsed.error());
  const std::vector<uint8_t> again = dds::ContentBytes(*parsed);
  FUZZ_CHECK(std::equal(again.begin(), again.end(), input.begin(), input.end()),
             "a box content that parses is not the encoding of what it parses to");
}

void Outsider(std::span<const uint8_t> in) {
  if (in.size() < 26) return;
  const auto channel = static_cast<Channel>(1 + in[0] % kChannelCount);
  Seal seal;
  auto u64 = [&](size_t at) {
    uint64_t v = 0;
    for (size_t i = 0; i < 8; ++i) v |= uint64_t{in[at + i]} << (8 * i);
    return v;
  };
  seal.signer = 1 + u64(1) % 3;  // mostly serials the keyring believes
  seal.session = u64(9);
  seal.seq = u64(17) % 1000;
  const size_t tag = std::min<size_t>(in[25], in.size() - 26) % 65;
  seal.tag.assign(in.begin() + 26, in.begin() + 26 + static_cast<std::ptrdiff_t>(tag));
  const std::span<const uint8_t> body = in.subspan(26 + tag);
  Keyring ring = Ring();
  auto signed_result = ring.CheckSigned(channel, seal, body, kNow);
  FUZZ_CHECK(!signed_result.ok(), "a made-up signature was believed");
  CheckRefusal(signed_result.error());
  auto boxed = ring.OpenBox(channel, seal, Robot2().credential.serial, body.first(body.size() / 2),
                            body.subspan(body.size() / 2), kNow);
  FUZZ_CHECK(!boxed.ok(), "a made-up box opened");
  CheckRefusal(boxed.error());
  FUZZ_CHECK(ring.refused_total() == 2, "a refusal was not counted once");
}

void Mutated(std::span<const uint8_t> in) {
  const std::vector<uint8_t> body = {1, 2, 3, 4, 5, 6, 7, 8};
  Sealer sealer(Robot1(), kDomain, 77);
  const Seal genuine = sealer.Sign(Channel::kBeacon, body).value();
  const Sealer::Boxed box = sealer.Box(Channel::kProofReply, Robot2().credential, body, body).value();
  // The fields in one buffer: session, seq, tag, body (signed); tag, body,
  // ciphertext (boxed). The input is XORed over them.
  auto mutate = [&](std::vector<uint8_t> bytes) {
    for (size_t i = 0; i < bytes.size() && i < in.size(); ++i) bytes[i] ^= in[i];
    return bytes;
  };
  auto put = [](std::vector<uint8_t>& out, uint64_t v) {
    for (int i = 0; i < 8; ++i) out.push_back(static_cast<uint8_t>(v >> (8 * i)));
  };
  std::vector<uint8_t> flat;
  put(flat, genuine.session);
  put(flat, genuine.seq);
  flat.insert(flat.end(), genuine.tag.begin(), genuine.tag.end());
  flat.insert(flat.end(), body.begin(), body.end());
  const std::vector<uint8_t> m = mutate(flat);
  const bool changed = m != flat;
  auto u64 = [&](size_t at) {
    uint64_t v = 0;
    for (size_t i = 0; i < 8; ++i) v |= uint64_t{m[at + i]} << (8 * i);
    return v;
  };
  Seal s{genuine.signer, u64(0), u64(8), std::vector<uint8_t>(m.begin() + 16, m.begin() + 80)};
  Keyring ring = Ring();
  auto r = ring.CheckSigned(Channel::kBeacon, s, std::span(m).subspan(80), kNow);
  FUZZ_CHECK(r.ok() != changed, changed ? "a changed signed sample was believed" : "a genuine signed sample was refused");
  if (!changed) FUZZ_CHECK(!ring.CheckSigned(Channel::kBeacon, s, std::span(m).subspan(80), kNow).ok(), "a replay passed");

  std::vector<uint8_t> bflat = box.seal.tag;
  bflat.insert(bflat.end(), body.begin(), body.end());
  bflat.insert(bflat.end(), box.ciphertext.begin(), box.ciphertext.end());
  const std::vector<uint8_t> bm = mutate(bflat);
  Seal bs = box.seal;
  bs.tag.assign(bm.begin(), bm.begin() + 16);
  auto o = ring.OpenBox(Channel::kProofReply, bs, Robot2().credential.serial, std::span(bm).subspan(16, 8),
                        std::span(bm).subspan(24), kNow);
  const bool bchanged = bm != bflat;
  FUZZ_CHECK(o.ok() != bchanged, bchanged ? "a changed box opened" : "a genuine box did not open");
  if (o.ok()) FUZZ_CHECK(o->plaintext == body, "a box opened to other bytes than were sealed");
}

void Run(std::span<const uint8_t> input) {
  if (input.empty()) return;
  const std::span<const uint8_t> rest = input.subspan(1);
  switch (input[0] % 5) {
    case 0: {
      auto c = DecodeCredential(rest);
      if (!c.ok()) return CheckRefusal(c.error());
      const std::vector<uint8_t> again = EncodeCredential(*c);
      FUZZ_CHECK(std::equal(again.begin(), again.end(), rest.begin(), rest.end()), "credential does not round-trip");
      Status s = CheckCredential(*c, FixtureOperatorPublicKey(), kNow);
      // Only the two the fuzzer may have copied from the seeds can pass.
      if (s.ok()) {
        FUZZ_CHECK(again == EncodeCredential(Robot1().credential) || again == EncodeCredential(Robot2().credential),
                   "a made-up credential passed the operator's signature");
      } else {
        CheckRefusal(s.error());
      }
      return;
    }
    case 1: {
      auto r = DecodeRevocation(rest);
      if (!r.ok()) return CheckRefusal(r.error());
      const std::vector<uint8_t> again = EncodeRevocation(*r);
      FUZZ_CHECK(std::equal(again.begin(), again.end(), rest.begin(), rest.end()), "revocation does not round-trip");
      Keyring ring = Ring();
      auto applied = ring.Revoke(*r);
      if (applied.ok()) {
        // Only the seed's genuine list (signatures are deterministic) can pass.
        FUZZ_CHECK(again == EncodeRevocation(SignRevocation(3, {7, 9}, FixtureOperatorKey()).value()),
                   "a made-up revocation list passed the operator's signature");
      } else {
        FUZZ_CHECK(ring.Find(Role::kRobot, 1) != nullptr, "a refused revocation revoked a credential");
      }
      return;
    }
    case 2:
      CheckContent(rest, dds::ParseSensorEventContent(rest));
      CheckContent(rest, dds::ParsePerceptionContent(rest));
      CheckContent(rest, dds::ParseMotionCommandContent(rest));
      return;
    case 3:
      return Outsider(rest);
    default:
      return Mutated(rest);
  }
}

}  // namespace
}  // namespace swarmproof::fuzz

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  swarmproof::fuzz::Run({data, size});
  return 0;
}
