// libFuzzer target: any bytes through the readers of the native formats (model, mesh,
// animation, gestures) give data or errors with a place, never a crash, a leak, a hang or
// undefined behaviour; what a reader accepts, its writer writes and the reader reads back.
#include "formats/nativeformats.h"

#include <cstdint>
#include <cstdlib>

using namespace mpml3d;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size < 1) return 0;
    // The first byte picks the format; the rest is the file.
    const int format = data[0] % 4;
    const QByteArray xml(reinterpret_cast<const char *>(data + 1), qsizetype(size - 1));
    const QString name = QStringLiteral("fuzz.xml");
    formats::FormatErrors errors;
    auto placed = [&errors]() {
        for (const formats::FormatError &e : errors)
            if (e.message.isEmpty() || e.line < 0 || e.column < 0) std::abort();
    };
    switch (format) {
    case 0: {
        anim::Mesh m;
        if (formats::parseMesh(xml, name, m, errors)) {
            anim::Mesh again;
            if (!formats::parseMesh(formats::serializeMesh(m), name, again, errors)) std::abort();
        }
        break;
    }
    case 1: {
        anim::Clip c;
        if (formats::parseAnimation(xml, name, c, errors)) {
            anim::Clip again;
            if (!formats::parseAnimation(formats::serializeAnimation(c), name, again, errors))
                std::abort();
        }
        break;
    }
    case 2: {
        anim::Model m;
        QStringList meshes;
        if (formats::parseModel(xml, name, m, meshes, errors)) {
            anim::Model again;
            QStringList meshesAgain;
            if (!formats::parseModel(formats::serializeModel(m, meshes), name, again, meshesAgain,
                                     errors))
                std::abort();
        }
        break;
    }
    default: {
        anim::GestureCatalog c;
        if (formats::parseCatalog(xml, name, c, errors)) {
            anim::GestureCatalog again;
            if (!formats::parseCatalog(formats::serializeCatalog(c), name, again, errors))
                std::abort();
        }
        break;
    }
    }
    placed();
    return 0;
}
