// mpml3d-make-characters: writes the default character (resources/characters/mannequin):
// model, meshes, gesture catalog and animations, all made here from code, deterministic.
//
//   mpml3d-make-characters [--out CHARACTERS_DIR] [--preview PNG_DIR]

#include "body.h"
#include "face.h"
#include "gestures.h"
#include "preview.h"
#include "rig.h"

#include "formats/nativeformats.h"

#include <QCoreApplication>
#include <QDir>
#include <QFileInfo>
#include <QPainter>
#include <QTextStream>

#include <cstdio>

using namespace mpml3d;
using namespace mpml3d::generator;

namespace {

QTextStream &err()
{
    static QTextStream s(stderr);
    return s;
}

anim::Model makeModel(const Rig &rig)
{
    anim::Model model;
    model.name = "mannequin";
    model.skeleton = rig.skeleton();
    for (anim::Mesh &m : makeBodyMeshes(rig))
        model.meshes.push_back(std::move(m));
    for (anim::Mesh &m : makeHeadMeshes(rig))
        model.meshes.push_back(std::move(m));
    return model;
}

bool report(const formats::FormatErrors &errors)
{
    for (const formats::FormatError &e : errors)
        err() << e.toString() << "\n";
    err().flush();
    return errors.isEmpty();
}

bool writeCharacter(const QString &folder, const anim::Model &model, const GestureSet &gestures)
{
    if (!QDir().mkpath(folder + "/animations")) {
        err() << "cannot create " << folder << "\n";
        return false;
    }
    formats::FormatErrors errors;
    bool ok = formats::writeModel(folder + "/mannequin.model.xml", model, errors);
    ok = formats::writeCatalog(folder + "/gestures.xml", gestures.catalog, errors) && ok;
    for (const AnimationFile &f : gestures.files)
        ok = formats::writeAnimation(folder + "/" + QString::fromStdString(f.path), f.clip,
                                     errors) &&
             ok;
    return report(errors) && ok;
}

/// The clip of a catalog animation file.
const anim::Clip &clipOf(const GestureSet &g, const std::string &file)
{
    for (const AnimationFile &f : g.files)
        if (f.path == "animations/" + file + ".anim.xml") return f.clip;
    throw std::logic_error("no animation " + file);
}

anim::Pose poseAt(const Rig &rig, const anim::Clip &clip, float t)
{
    anim::Clip bound = clip;
    bound.bind(rig.skeleton());
    anim::Pose pose = anim::Pose::rest(rig.skeleton());
    anim::sampleClip(bound, t, pose);
    return pose;
}

bool writePreviews(const QString &dir, const Rig &rig, const anim::Model &model,
                   const GestureSet &g)
{
    QDir().mkpath(dir);
    const anim::Pose rest = anim::Pose::rest(rig.skeleton());
    bool ok = true;
    auto save = [&](const QString &name, const anim::Pose &pose,
                    const std::map<std::string, float> &morphs, const Camera &camera) {
        const QString path = dir + "/" + name + ".png";
        if (!renderPreview(model, pose, morphs, camera).save(path)) {
            err() << "cannot write " << path << "\n";
            ok = false;
        }
    };
    Camera front, side, back, quarter;
    side.yawDeg = 90;
    back.yawDeg = 180;
    quarter.yawDeg = 35;
    save("rest_front", rest, {}, front);
    save("rest_side", rest, {}, side);
    save("rest_threequarter", rest, {}, quarter);
    auto stroke = [&](const std::string &file, float share) {
        const anim::Clip &c = clipOf(g, file);
        const float b = c.performBegin(), e = c.performEnd();
        return poseAt(rig, c, b + share * (e - b));
    };
    save("beat_stroke", stroke("beat_slow_large", 0.55f), {}, front);
    save("point_right_high", stroke("point_right_high", 0.5f), {}, front);
    save("point_left_low", stroke("point_left_low", 0.5f), {}, quarter);
    save("wave", stroke("wave_slow_large", 0.25f), {{"smile", 0.6f}}, front);
    save("armsFolded_hold", stroke("armsFolded", 0.3f), {}, front);
    save("armsFolded_side", stroke("armsFolded", 0.3f), {}, side);
    save("handsBehindBack_hold", stroke("handsBehindBack", 0.3f), {}, front);
    save("handsBehindBack_back", stroke("handsBehindBack", 0.3f), {}, back);
    save("think_hold", stroke("think", 0.3f), {}, quarter);
    save("shrug_stroke", stroke("shrug_large", 0.2f), {}, front);
    save("invite_stroke", stroke("invite_large", 0.5f), {}, quarter);
    Camera face;
    face.center = {0, 1.585f, 0};
    face.pixelsPerMetre = 2600;
    face.width = face.height = 640;
    save("face_rest", rest, {}, face);
    save("face_smile_O", rest, {{"smile", 1}, {"viseme_O", 1}}, face);
    Camera faceQuarter = face;
    faceQuarter.yawDeg = 40;
    save("face_threequarter", rest, {}, faceQuarter);
    // Contact sheets: every morph target, and frames through the gestures with vital phases
    // (to check that the arms stay clear of the body).
    auto sheet = [&](const QString &name, const std::vector<QImage> &images, int columns) {
        const int w = images.front().width(), h = images.front().height();
        const int rows = (int(images.size()) + columns - 1) / columns;
        QImage out(w * columns, h * rows, QImage::Format_RGB32);
        out.fill(QColor(200, 204, 212));
        QPainter p(&out);
        for (size_t i = 0; i < images.size(); ++i)
            p.drawImage(int(i) % columns * w, int(i) / columns * h, images[i]);
        p.end();
        if (!out.save(dir + "/" + name + ".png")) ok = false;
    };
    Camera small = face;
    small.width = small.height = 280;
    small.pixelsPerMetre = 1150;
    std::vector<QImage> faces;
    for (const std::string &m : faceMorphNames())
        faces.push_back(renderPreview(model, rest, {{m, 1}}, small));
    sheet("face_morphs", faces, 5);
    Camera frame = front;
    frame.width = 300;
    frame.height = 470;
    frame.pixelsPerMetre = 250;
    for (const char *file : {"armsFolded", "handsBehindBack", "think", "wave_fast_large"}) {
        const anim::Clip &c = clipOf(g, file);
        std::vector<QImage> frames;
        for (int k = 0; k < 10; ++k) {
            Camera cam = frame;
            cam.yawDeg = std::string(file) == "handsBehindBack" ? 150 : 35;
            frames.push_back(
                renderPreview(model, poseAt(rig, c, c.duration * float(k) / 9), {}, cam));
        }
        sheet(QString("sequence_%1").arg(file), frames, 5);
    }
    return ok;
}

} // namespace

int main(int argc, char **argv)
{
    QCoreApplication app(argc, argv);
    QString out = QStringLiteral(MPML3D_CHARACTERS_DIR), preview;
    const QStringList args = app.arguments();
    for (int i = 1; i < args.size(); ++i) {
        if (args[i] == "--out" && i + 1 < args.size())
            out = args[++i];
        else if (args[i] == "--preview" && i + 1 < args.size())
            preview = args[++i];
        else {
            err() << "usage: mpml3d-make-characters [--out CHARACTERS_DIR] [--preview PNG_DIR]\n";
            return 2;
        }
    }
    const Rig rig(makeSkeleton());
    if (const std::string problem = rig.skeleton().validate(); !problem.empty()) {
        err() << "skeleton: " << QString::fromStdString(problem) << "\n";
        return 1;
    }
    const anim::Model model = makeModel(rig);
    for (const anim::Mesh &m : model.meshes)
        if (const std::string problem = m.validate(rig.skeleton().size()); !problem.empty()) {
            err() << QString::fromStdString(problem) << "\n";
            return 1;
        }
    const GestureSet gestures = makeGestures(rig, "mannequin.model.xml");
    for (const AnimationFile &f : gestures.files)
        if (const std::string problem = f.clip.validate(); !problem.empty()) {
            err() << QString::fromStdString(f.path) << ": " << QString::fromStdString(problem)
                  << "\n";
            return 1;
        }
    const QString folder = QFileInfo(out).absoluteFilePath() + "/mannequin";
    if (!writeCharacter(folder, model, gestures)) return 1;
    if (!preview.isEmpty() && !writePreviews(preview, rig, model, gestures)) return 1;
    return 0;
}
