// --threads N for a whole command: caps every TBB algorithm of the process at N threads
// (texture decode, light setup, skinning and morphing, flattening, rendering), not only
// the render loop, which has its own arena of the same size. A thumbnail service that
// runs one glint per core with --threads 1 then gets one busy core per glint.
#pragma once

#include <tbb/global_control.h>

#include <optional>

namespace glint::apps {

class ThreadLimit {
public:
    // 0 or less: no cap (all cores).
    explicit ThreadLimit(int threads) {
        if (threads > 0)
            control_.emplace(tbb::global_control::max_allowed_parallelism,
                             static_cast<size_t>(threads));
    }

    // The process's current cap on parallel threads (the number of cores without one).
    static size_t current() {
        return tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism);
    }

private:
    std::optional<tbb::global_control> control_;
};

}  // namespace glint::apps
