#include "reflection_classifier/surface_sharing.h"

#include <algorithm>

#include "reflection_classifier/postfilter.h"

namespace reflection_classifier {

namespace {

// `into` takes what `from` knows when `from` rests on more observations (or `into` is untyped).
void takeVerdict(GlobalSurface& into, const GlobalSurface& from) {
  if (from.material == Material::kUnknown) return;
  if (into.material != Material::kUnknown &&
      into.evidence.observations >= from.evidence.observations)
    return;
  into.material = from.material;
  into.confidence = from.confidence;
  into.evidence = from.evidence;
}

}  // namespace

std::vector<GlobalSurface> SharedSurfaces::merge(const std::string& robot,
                                                 const std::vector<GlobalSurface>& theirs,
                                                 std::vector<GlobalSurface> own,
                                                 const PostFilterOptions& o) {
  uint32_t next_id = 1;
  for (const GlobalSurface& s : own) next_id = std::max(next_id, s.id + 1);
  for (const GlobalSurface& their : theirs) {
    const auto key = std::make_pair(robot, their.id);
    auto same = own.end();
    // The surface it became the last time, if it is still there ...
    const auto known = own_id_.find(key);
    if (known != own_id_.end())
      same = std::find_if(own.begin(), own.end(),
                          [&](const GlobalSurface& s) { return s.id == known->second; });
    // ... else one of the own on its line.
    if (same == own.end())
      same = std::find_if(own.begin(), own.end(), [&](const GlobalSurface& s) {
        GlobalSurface probe = s;
        return absorbSurface(probe, their, o);
      });
    if (same == own.end()) {
      GlobalSurface joined = their;
      joined.id = next_id++;
      own.push_back(joined);
      own_id_[key] = joined.id;
      continue;
    }
    own_id_[key] = same->id;
    GlobalSurface grown = *same;
    if (absorbSurface(grown, their, o)) {
      same->start = grown.start;
      same->end = grown.end;
    }
    takeVerdict(*same, their);
  }
  return own;
}

}  // namespace reflection_classifier
