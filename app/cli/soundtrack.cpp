#include "soundtrack.h"

#include "presentation.h"
#include "speech/wav.h"

namespace mpml3d::cli {

bool writeSpeechTrack(const player::SpeechTrack &track, double seconds, const QString &path,
                      const char *command)
{
    QString error;
    const auto samples = track.render(track.sampleAt(seconds));
    if (speech::writeWav(path, samples, track.sampleRate(), &error)) return true;
    writeText(stderr, QStringLiteral("mpml3d %1: %2\n").arg(QLatin1StringView(command), error));
    return false;
}

} // namespace mpml3d::cli
