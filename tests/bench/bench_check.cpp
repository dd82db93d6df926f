// The whole command, as a user runs it: `mpml3d check` on examples/yuki-and-ken.mpml3d
// (2.6 KB, two humans of the default character) as a process, wall time per run, beside the
// process start alone (`mpml3d help`). Each repetition is one run; read the medians (wall,
// and child_cpu_ms: the child's user + system time, which a loaded machine inflates less).
//
// MPML3D_CHECK_BASELINE=/path/to/an/older/mpml3d adds the same two for that binary, in the
// same run, so that before and after compare on the same machine under the same load.
#include <benchmark/benchmark.h>

#include <chrono>
#include <cstdlib>
#include <fcntl.h>
#include <spawn.h>
#include <string>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>
#include <vector>

extern char **environ;

namespace {

const std::string kExample = MPML3D_SOURCE_DIR "/examples/yuki-and-ken.mpml3d";

/// Runs `argv` with stdout and stderr to /dev/null; its exit status, -1 if it did not run.
/// `cpuSeconds` receives the user and system time the child used.
int runProcess(const std::vector<std::string> &argv, double &cpuSeconds)
{
    std::vector<char *> args;
    for (const std::string &a : argv)
        args.push_back(const_cast<char *>(a.c_str()));
    args.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
    posix_spawn_file_actions_addopen(&actions, 2, "/dev/null", O_WRONLY, 0);
    pid_t pid = 0;
    const int spawned = posix_spawn(&pid, args[0], &actions, nullptr, args.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    if (spawned != 0) return -1;
    int status = 0;
    rusage usage{};
    if (wait4(pid, &status, 0, &usage) != pid || !WIFEXITED(status)) return -1;
    cpuSeconds = double(usage.ru_utime.tv_sec + usage.ru_stime.tv_sec) +
                 double(usage.ru_utime.tv_usec + usage.ru_stime.tv_usec) * 1e-6;
    return WEXITSTATUS(status);
}

void command(benchmark::State &state, std::string binary, std::vector<std::string> args)
{
    args.insert(args.begin(), binary);
    double cpu = 0;
    for (auto _ : state) {
        const auto begin = std::chrono::steady_clock::now();
        const int status = runProcess(args, cpu);
        const auto end = std::chrono::steady_clock::now();
        if (status != 0) {
            state.SkipWithError("the command failed");
            return;
        }
        state.SetIterationTime(std::chrono::duration<double>(end - begin).count());
    }
    // The child's CPU time: what the wall time is on an idle machine, for a process that
    // runs on one thread.
    state.counters["child_cpu_ms"] = cpu * 1e3;
}

void add(const std::string &label, const std::string &binary)
{
    for (auto [name, args] : {std::pair{"check", std::vector<std::string>{"check", kExample}},
                              std::pair{"start", std::vector<std::string>{"help"}}})
        benchmark::RegisterBenchmark((std::string(name) + "/" + label).c_str(), command, binary,
                                     args)
            ->UseManualTime()
            ->Unit(benchmark::kMillisecond)
            ->Iterations(1)
            ->Repetitions(21)
            ->ReportAggregatesOnly(true);
}

} // namespace

int main(int argc, char **argv)
{
    add("now", MPML3D_CLI);
    if (const char *baseline = std::getenv("MPML3D_CHECK_BASELINE"); baseline && *baseline)
        add("baseline", baseline);
    benchmark::Initialize(&argc, argv);
    if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    return 0;
}
