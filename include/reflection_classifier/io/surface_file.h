// The surfaces file: the `surfaces:` list that classify_bag's report and the PostFilter's
// save_surfaces write (id, material, confidence, ends, evidence), read back as the known
// surfaces of a building. Other keys of a report are left alone, so a report loads as it is.
// ROS-free.
#pragma once

#include <yaml-cpp/emitter.h>

#include <string>
#include <vector>

#include "reflection_classifier/global_surface.h"

namespace reflection_classifier {

// The surfaces as a YAML sequence, one map per surface.
void emitSurfaces(YAML::Emitter& out, const std::vector<GlobalSurface>& surfaces);

struct SurfacesFile {
  std::string frame_id;  // the fixed frame the ends are in; empty when the file does not say
  std::vector<GlobalSurface> surfaces;
};

// `{frame_id: F, surfaces: [...]}` to `path`, through a temporary file renamed over it so that a
// reader never sees half a file. False with the reason in `error`.
bool writeSurfacesFile(const std::string& path, const SurfacesFile& file, std::string& error);

// The surfaces of `path`. False with every problem in `errors`, each naming the entry and the
// key ("surfaces[2].end: ..."); `file` is then not to be used. Ids must be unique and non-zero;
// evidence is optional (a hand-written file may give only material and ends).
bool readSurfacesFile(const std::string& path, SurfacesFile& file,
                      std::vector<std::string>& errors);
// The same for a file's text; `source` names it in the errors.
bool parseSurfacesFile(const std::string& yaml_text, const std::string& source, SurfacesFile& file,
                       std::vector<std::string>& errors);

}  // namespace reflection_classifier
