// Process resource figures for --stats and reports.
#pragma once

#include <sys/resource.h>

namespace glint::apps {

// Peak resident set size of this process so far, in MiB (Linux reports ru_maxrss in KiB).
inline double peak_resident_mib() {
    struct rusage usage {};
    if (getrusage(RUSAGE_SELF, &usage) != 0) return 0.0;
    return static_cast<double>(usage.ru_maxrss) / 1024.0;
}

}  // namespace glint::apps
