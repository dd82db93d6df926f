#include "headless.h"

#include <cerrno>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <string>

#include <fcntl.h>
#include <poll.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

namespace mpml3d::viewport {

HeadlessDisplay::~HeadlessDisplay()
{
    if (m_pid <= 0) return;
    ::kill(pid_t(m_pid), SIGTERM);
    int status = 0;
    ::waitpid(pid_t(m_pid), &status, 0);
}

bool HeadlessDisplay::ensure(QString *error)
{
    auto set = [](const char *name) {
        const char *v = std::getenv(name);
        return v && *v;
    };
    if (set("DISPLAY") || set("WAYLAND_DISPLAY") || set("QT_QPA_PLATFORM")) return true;
    int fds[2];
    if (::pipe2(fds, O_CLOEXEC) != 0) {
        if (error)
            *error = QStringLiteral("no display, and no pipe to start Xvfb: %1")
                         .arg(QString::fromLocal8Bit(std::strerror(errno)));
        return false;
    }
    const pid_t pid = ::fork();
    if (pid == 0) {
        // The child: Xvfb writes its display number to the pipe once it accepts clients,
        // and ends with its parent.
        ::prctl(PR_SET_PDEATHSIG, SIGTERM);
        ::close(fds[0]);
        ::fcntl(fds[1], F_SETFD, 0); // keep the write end across exec
        const int devnull = ::open("/dev/null", O_RDWR);
        if (devnull >= 0) {
            ::dup2(devnull, STDIN_FILENO);
            ::dup2(devnull, STDOUT_FILENO);
            ::dup2(devnull, STDERR_FILENO);
        }
        const std::string fd = std::to_string(fds[1]);
        ::execlp("Xvfb", "Xvfb", "-displayfd", fd.c_str(), "-screen", "0", "1920x1080x24",
                 "-nolisten", "tcp", static_cast<char *>(nullptr));
        ::_exit(127);
    }
    ::close(fds[1]);
    if (pid < 0) {
        ::close(fds[0]);
        if (error) *error = QStringLiteral("no display, and Xvfb could not be started");
        return false;
    }
    m_pid = pid;
    std::string number;
    pollfd p{fds[0], POLLIN, 0};
    char c = 0;
    while (::poll(&p, 1, 15000) > 0 && ::read(fds[0], &c, 1) == 1 && c != '\n')
        number += c;
    ::close(fds[0]);
    if (number.empty()) {
        if (error)
            *error = QStringLiteral("no display, and Xvfb did not start (install the xvfb "
                                    "package, or run under xvfb-run -a)");
        return false;
    }
    ::setenv("DISPLAY", (":" + number).c_str(), 1);
    return true;
}

} // namespace mpml3d::viewport
