// TreeFetch: a robot's side of getting the tree a signed head names
// (mission/announcement.h, HeadAnnouncement) from sources it does not trust,
// chunk by chunk: which chunk to ask which source for, when to give up on a
// request, and who is a forger. Each answer is checked by a TreeAssembler
// (merkle/tree_assembler.h) before anything of it is kept. The shell sends
// the requests and hands back the answers; time is an input.
//
// Sources are named by the shell (the serial of the credential that sealed
// an answer, so that a forger cannot speak as an honest source) and offered
// when they claim to hold the tree (a beacon with the signed root, the
// operator's push process). Candidates are the peers the robot believes but
// has not heard claim the tree (every robot credential): a robot that
// joins late, out of range of every holder, after the push process has
// gone, still gets the tree. The policy:
//   - a candidate is asked only once the fetch has run candidate_after_ms
//     and no source that claims the tree can be asked (none offered, or
//     every one a forger or resting): a candidate that lacks the tree stays
//     silent, and its request holds its chunk until it times out. A
//     candidate that answers, or is offered, is a claiming source from then;
//   - at most max_in_flight requests at once and max_per_source to one
//     source, each for a chunk no other request is out for, lowest chunks
//     first; the source with the fewest requests out, then the one asked
//     longest ago, is asked next;
//   - only the answer to an outstanding request (that chunk, from that
//     source) is checked; anything else is dropped as unsolicited, blaming
//     nobody, so a flood of chunks costs a lookup each and never a hash: a
//     fetch checks at most as many chunks as it sent requests;
//   - a source whose answer is refused is a forger: it is never asked again
//     for this tree, and its other requests are given up, their chunks asked
//     of others;
//   - a request unanswered for request_timeout_ms (first_request_timeout_ms
//     while its source has never answered) is given up and its chunk
//     asked again, of another source when there is one; a source that lets
//     max_silences requests in a row time out rests for rest_ms (it may have
//     left range or be busy: silence is no forgery);
//   - the answer to a request that timed out still counts when it comes
//     while its chunk is missing (checked as any answer, once per request):
//     with 100 robots fetching at once, a holder's writer to each asker is
//     discovered seconds late, and the late answers were all dropped while
//     every re-request made another holder another writer. A late answer
//     also ends the source's rest: it is there.
//
// Invariants: every outstanding request is for a chunk not held, to a
// source that is not a forger; no chunk has two requests out; every
// (chunk, source) in timed_out_ was asked and not yet answered, so a fetch
// still checks at most as many chunks as it sent requests.
//
// Thread-safety: none; one owner.
#ifndef SWARMPROOF_SYNC_TREE_FETCH_H_
#define SWARMPROOF_SYNC_TREE_FETCH_H_

#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <utility>
#include <vector>

#include "merkle/chunk_proof.h"
#include "merkle/tree_assembler.h"
#include "util/result.h"

namespace swarmproof {

struct TreeFetchConfig {
  size_t max_in_flight = 8;
  size_t max_per_source = 2;
  uint64_t request_timeout_ms = 3000;
  uint32_t max_silences = 2;
  uint64_t rest_ms = 10000;
  // For a source that has not answered yet: its answer comes only once the
  // asker has discovered its writer (platform/dds/chunk_reply_writers.h),
  // seconds when a whole swarm starts fetching at once, and each source
  // asked instead makes another writer.
  uint64_t first_request_timeout_ms = 5000;
  // Before this, only claiming sources are asked: the push process's
  // credential and the holders' beacons come within a second or two.
  uint64_t candidate_after_ms = 3000;
};

class TreeFetch {
 public:
  // REQUIRES: as TreeAssembler's; config's counts >= 1
  TreeFetch(TreeScheme scheme, HashAlgorithm algorithm, const ChunkTarget& target, TreeFetchConfig config = {});

  const ChunkTarget& target() const { return assembler_.target(); }
  uint64_t chunks() const { return assembler_.chunks(); }
  uint64_t held() const { return assembler_.held(); }
  bool complete() const { return assembler_.complete(); }

  // A source that says it holds the tree. Offering one again changes
  // nothing; a forger stays one.
  void Offer(uint64_t source);
  // A peer that may hold the tree. Offering a source as a candidate, or
  // one again, changes nothing.
  void OfferCandidate(uint64_t source);
  bool IsForger(uint64_t source) const;

  struct Request {
    uint64_t source = 0;
    uint64_t chunk = 0;
    friend bool operator==(const Request&, const Request&) = default;
  };
  // Gives up the requests that timed out and returns those to send now.
  std::vector<Request> Poll(uint64_t now_ms);

  struct Answer {
    enum class Kind {
      kKept,         // checked and kept (also a late answer to a request that timed out)
      kUnsolicited,  // not the answer to an outstanding request: dropped unchecked
      kForged,       // refused (`error` says why): `source` is a forger from now on
    };
    Kind kind;
    std::optional<ChunkError> error;
  };
  Answer Take(uint64_t source, const TreeChunk& chunk);

  struct Counters {
    uint64_t requests = 0;
    uint64_t kept = 0;
    uint64_t forged = 0;
    uint64_t unsolicited = 0;
    uint64_t timed_out = 0;
    uint64_t late = 0;  // of kept: answers to requests that had timed out
    uint64_t forgers = 0;
    uint64_t candidate_requests = 0;  // of requests: to candidates
  };
  const Counters& counters() const { return counters_; }

  // REQUIRES: complete(); the fetch is spent after.
  Result<MerkleTree> Finish() { return assembler_.Finish(); }

 private:
  struct Source {
    size_t in_flight = 0;
    bool asked = false;
    uint64_t last_asked_ms = 0;
    uint32_t silences = 0;
    uint64_t resting_until_ms = 0;
    bool answered = false;  // kept a chunk of it
    bool forger = false;
    bool claims = true;  // false for a candidate
  };
  struct Outstanding {
    uint64_t source = 0;
    uint64_t sent_ms = 0;
  };
  // The source to ask next, other than `avoid` if any other may be asked.
  // Claiming sources only while any of them can be asked at all.
  std::optional<uint64_t> Pick(uint64_t now_ms, std::optional<uint64_t> avoid) const;
  std::optional<uint64_t> PickAmong(bool claiming, uint64_t now_ms, std::optional<uint64_t> avoid, bool* live) const;
  void GiveUp(std::map<uint64_t, Outstanding>::iterator request);

  TreeAssembler assembler_;
  TreeFetchConfig config_;
  std::map<uint64_t, Source> sources_;
  std::map<uint64_t, Outstanding> outstanding_;  // by chunk
  std::map<uint64_t, uint64_t> timed_out_from_;  // chunk -> the source whose request for it timed out last
  std::set<std::pair<uint64_t, uint64_t>> timed_out_;  // (chunk, source) asked, timed out, not yet answered
  Counters counters_;
  std::optional<uint64_t> started_ms_;  // the first Poll
};

}  // namespace swarmproof

#endif  // SWARMPROOF_SYNC_TREE_FETCH_H_
