#include "tests/tampered-robot/malformed_samples.h"

#include <cmath>
#include <limits>

namespace swarmproof {

swarmproof_wire_Hash MalformedSamples::Bytes(size_t length, uint8_t fill) {
  bytes_.emplace_back(length, fill);
  std::vector<uint8_t>& b = bytes_.back();
  const auto n = static_cast<uint32_t>(length);
  return swarmproof_wire_Hash{n, n, b.empty() ? nullptr : b.data(), false};
}

swarmproof_wire_Hash MalformedSamples::Copy(const Digest& d) {
  bytes_.emplace_back(d.data(), d.data() + d.size());
  std::vector<uint8_t>& b = bytes_.back();
  const auto n = static_cast<uint32_t>(b.size());
  return swarmproof_wire_Hash{n, n, b.data(), false};
}

MalformedSamples::MalformedSamples(RobotId from, const Digest& root, uint64_t n, Position at) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const size_t h = root.size();

  auto beacon = [&] {
    swarmproof_wire_Beacon b{};
    b.from = from;
    b.root = Copy(root);
    b.index = n;
    b.x = at.x;
    b.y = at.y;
    return b;
  };
  auto add = [&](std::string what, auto sample) { samples_.push_back({std::move(what), sample}); };
  {
    auto b = beacon();
    b.root = Bytes(h - 1, 0xab);
    add("beacon root one byte short", b);
  }
  {
    auto b = beacon();
    b.root = Bytes(0, 0);
    add("beacon with an empty root", b);
  }
  {
    auto b = beacon();
    b.x = nan;
    add("beacon at a NaN position", b);
  }
  {
    auto b = beacon();
    b.y = -inf;
    add("beacon at an infinite position", b);
  }

  auto query = [&] {
    swarmproof_wire_ProofQuery q{};
    q.from = from;
    q.to = from + 1;
    q.root = Copy(root);
    q.query_id = 1;
    q.start = 0;
    q.count = 1;
    q.x = at.x;
    q.y = at.y;
    return q;
  };
  {
    auto q = query();
    q.count = 0;
    add("query for no proof", q);
  }
  {
    auto q = query();
    q.count = kMaxProofsPerQuery + 1;
    add("query for more proofs than allowed", q);
  }
  {
    auto q = query();
    q.start = std::numeric_limits<uint64_t>::max() - 1;
    q.count = 4;
    add("query whose range overflows", q);
  }
  {
    auto q = query();
    q.root = Bytes(16, 0x5a);
    add("query with a 16-byte root", q);
  }
  {
    auto q = query();
    q.x = inf;
    add("query from an infinite position", q);
  }

  auto reply = [&] {
    swarmproof_wire_ProofReply r{};
    r.from = from;
    r.to = from + 1;
    r.root = Copy(root);
    r.query_id = 1;
    r.index = 0;
    r.size = n;
    r.h_s = Bytes(h, 0x11);
    r.h_a = Bytes(h, 0x22);
    r.h_l = Bytes(0, 0);
    r.path = dds_sequence_swarmproof_wire_Hash{0, 0, nullptr, false};
    r.x = at.x;
    r.y = at.y;
    return r;
  };
  auto with_path = [&](swarmproof_wire_ProofReply r, size_t length, size_t hash_length) {
    std::vector<swarmproof_wire_Hash> path;
    for (size_t i = 0; i < length; ++i) path.push_back(Bytes(i + 1 == length ? hash_length : h, 0x33));
    paths_.push_back(std::move(path));
    const auto len = static_cast<uint32_t>(length);
    r.path = dds_sequence_swarmproof_wire_Hash{len, len, paths_.back().data(), false};
    return r;
  };
  {
    auto r = reply();
    r.size = 0;
    add("proof in a tree of size 0", r);
  }
  {
    auto r = reply();
    r.index = n;
    add("proof of an index outside its tree", r);
  }
  {
    auto r = reply();
    r.h_s = Bytes(h - 1, 0x11);
    add("proof whose h_s is one byte short", r);
  }
  {
    auto r = reply();
    r.h_a = Bytes(0, 0);
    add("proof with an empty h_a", r);
  }
  {
    auto r = reply();
    r.h_l = Bytes(h / 2, 0x44);
    add("proof whose h_l is half a hash", r);
  }
  add("proof whose last path hash is one byte too long", with_path(reply(), 3, h + 1));
  add("proof with a path above its bound", with_path(reply(), kMaxPathLength + 1, h));
  {
    auto r = reply();
    r.x = nan;
    add("proof from a NaN position", r);
  }
}

}  // namespace swarmproof
