// The chain's options from a YAML parameters file, as classify_bag's --params reads it: keys at
// the top set every component that has them (echo_difference and surface_band reach both
// filters, as the nodes' yaml files hold the same values), the sections prefilter:, postfilter:
// and tsd_mapper: one each. Unknown keys and bad values are errors naming file and line. ROS-free.
#pragma once

#include <string>
#include <vector>

#include "reflection_classifier/chain.h"

namespace reflection_classifier {

// Reads `path` into `options`. False with every problem in `errors` ("file:line: what"); the
// options are then partly set and must not be used.
bool loadChainParams(const std::string& path, ChainOptions& options,
                     std::vector<std::string>& errors);
// The same for a file's text; `source` names it in the errors.
bool parseChainParams(const std::string& yaml_text, const std::string& source,
                      ChainOptions& options, std::vector<std::string>& errors);

}  // namespace reflection_classifier
