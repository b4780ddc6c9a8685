// Which body model file a tool reads when it is given none: one rule for the CLI (`--body`)
// and the Python module (`body=`), so that both find the same body and refuse a missing one
// with the same line.
#pragma once

#include <string>

namespace mdvae {

// $MDVAE_BODY when set, else data/body/neutral.npz of the source tree this was built from
// (the open body, smpl/open_body.h, that `mdvae make-body` writes).
std::string DefaultBodyPath();

// `path`, or DefaultBodyPath() when it is empty; throws mdvae::Error("<path>: body model not
// found (run `mdvae make-body` or pass --body)") when that file does not exist.
std::string ResolveBodyPath(const std::string& path);

}  // namespace mdvae
