// The chain's options from YAML parameters files, as classify_bag's and evaluate_scenes'
// --params read them, and the one routine that fills a component's options from named values,
// which the nodes use for their private parameters too. A file named after a component
// (prefilter.yaml, postfilter.yaml, tsd_mapper.yaml, as in config/) sets that component with its
// top-level keys, as chain.launch loads it into that node's namespace; any file may also hold the
// sections prefilter:, postfilter: and tsd_mapper:. Top-level keys of a file named otherwise,
// unknown keys and bad values are errors naming file and line. ROS-free.
#pragma once

#include <string>
#include <vector>

#include "reflection_classifier/chain.h"
#include "reflection_classifier/parameters.h"

namespace reflection_classifier {

enum class ChainComponent { kPreFilter, kPostFilter, kTsdMapper };

// Fills the part of `options` that `component`'s node reads from its private parameters: the
// pre-filter's options; the post-filter's, history's and pass-by's with pass_by_trigger; the
// mapper's with refine_from_history and calibrate_odometry. Appends one message per bad value.
void loadComponentParameters(ChainComponent component, const ParameterLookup& lookup,
                             ChainOptions& options, std::vector<std::string>& errors);

// Reads `path` into `options`. False with every problem in `errors` ("file:line: what"); the
// options are then partly set and must not be used.
bool loadChainParams(const std::string& path, ChainOptions& options,
                     std::vector<std::string>& errors);
// The same for a file's text; `source` names it in the errors and, by its file name, the
// component its top-level keys belong to.
bool parseChainParams(const std::string& yaml_text, const std::string& source,
                      ChainOptions& options, std::vector<std::string>& errors);

}  // namespace reflection_classifier
