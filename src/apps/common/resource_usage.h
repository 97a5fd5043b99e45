// Process resource figures for --stats and reports.
#pragma once

#include <sys/resource.h>
#include <unistd.h>

#include <cstdio>

namespace glint::apps {

// Peak resident set size of this process so far, in MiB (Linux reports ru_maxrss in KiB).
inline double peak_resident_mib() {
    struct rusage usage {};
    if (getrusage(RUSAGE_SELF, &usage) != 0) return 0.0;
    return static_cast<double>(usage.ru_maxrss) / 1024.0;
}

// Threads of this process now, from /proc/self/status; 0 when /proc is unavailable.
// Threads a library started stay until exit, so at the end of a command it counts
// every pool the command used.
inline int process_threads() {
    int threads = 0;
    if (FILE* f = std::fopen("/proc/self/status", "r")) {
        char line[256];
        while (std::fgets(line, sizeof(line), f))
            if (std::sscanf(line, "Threads: %d", &threads) == 1) break;
        std::fclose(f);
    }
    return threads;
}

// Seconds from this process's exec to now, from /proc/self/stat's start time (field 22,
// clock ticks since boot) and /proc/uptime; both tick at 1/100 s, so the figure is good
// to about 20 ms. Used to show the start-up cost (dynamic linking) a user cannot see from
// inside main. 0 when /proc is unavailable.
inline double seconds_since_process_start() {
    double uptime = 0.0;
    if (FILE* f = std::fopen("/proc/uptime", "r")) {
        if (std::fscanf(f, "%lf", &uptime) != 1) uptime = 0.0;
        std::fclose(f);
    }
    unsigned long long start_ticks = 0;
    if (FILE* f = std::fopen("/proc/self/stat", "r")) {
        // Skip "pid (comm)": comm may contain spaces, so find the last ')'.
        char buffer[1024];
        const size_t n = std::fread(buffer, 1, sizeof(buffer) - 1, f);
        std::fclose(f);
        buffer[n] = '\0';
        const char* p = nullptr;
        for (size_t i = 0; i < n; ++i)
            if (buffer[i] == ')') p = buffer + i + 1;
        // After ')': state (field 3) ... starttime is field 22, i.e. the 20th after ')'.
        if (p && std::sscanf(p, " %*c %*d %*d %*d %*d %*d %*u %*u %*u %*u %*u %*u %*u %*d "
                                "%*d %*d %*d %*d %*d %llu", &start_ticks) != 1)
            start_ticks = 0;
    }
    const long hz = sysconf(_SC_CLK_TCK);
    if (uptime <= 0.0 || start_ticks == 0 || hz <= 0) return 0.0;
    const double since = uptime - static_cast<double>(start_ticks) / static_cast<double>(hz);
    return since > 0.0 ? since : 0.0;
}

}  // namespace glint::apps
