// hss_operator.h — BlendshapeOperator over an HssMatrix: d = P·H·Q·w (paper eq. 2 without the neutral).
#pragma once
#include <memory>

#include "core/blendshape_operator.h"
#include "core/hss_matrix.h"

namespace fplay::core {

/// Wraps H (shares its storage). name() is "hss" or "hss-banded" (any banded basis). apply() is thread-safe.
std::unique_ptr<BlendshapeOperator> makeHssOperator(const HssMatrix& H);

}  // namespace fplay::core
