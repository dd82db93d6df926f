// The animation and gestures files.
#include "formats/nativeformats.h"

#include "formats_p.h"
#include "xmlinput_p.h"

#include <QDir>
#include <QFileInfo>
#include <QHash>

#include <cmath>
#include <unordered_set>

namespace mpml3d::formats {

using namespace detail;
using L1 = QLatin1StringView;

namespace detail {

namespace {

Place placeOf(const XmlInput &in, qint64 offset)
{
    Place p;
    in.place(offset, p.line, p.column);
    return p;
}

} // namespace

// --- Animation file ----------------------------------------------------------------------

bool parseAnimationImpl(const QByteArray &xml, const QString &fileName, anim::Clip &out,
                        AnimationPlaces *places, FormatErrors &errors, bool headOnly)
{
    XmlInput in(xml, fileName, errors);
    out = {};
    if (!in.readRoot(L1("Animation")) ||
        !in.allowAttributes({L1("version"), L1("name"), L1("duration")}) ||
        !in.string(L1("name"), out.name, false) || !in.number(L1("duration"), out.duration, true))
        return false;
    const qint64 rootOffset = in.elementOffset();
    if (places) places->root = placeOf(in, rootOffset);
    if (out.duration <= 0)
        return in.errorAtAttribute(u"duration", QStringLiteral("the duration must be a positive "
                                                               "number of seconds"));
    bool seenPhases = false;
    std::unordered_set<std::string> rotationJoints, translationJoints;
    while (in.nextChild()) {
        if (in.name() == u"Phases") {
            if (seenPhases)
                return in.errorAtElement(QStringLiteral("an animation has one <Phases> list"));
            seenPhases = true;
            if (!in.allowAttributes({})) return false;
            while (in.nextChild()) {
                if (in.name() != u"Phase") return in.unknownElement(L1("Phases"), "<Phase>");
                if (out.phases.size() >= 10000)
                    return in.errorAtElement(QStringLiteral("an animation has at most 10000 "
                                                            "phases"));
                anim::Phase p;
                if (!in.allowAttributes({L1("name"), L1("begin"), L1("end"), L1("performing"),
                                         L1("vital"), L1("vitalHold")}) ||
                    !in.string(L1("name"), p.name, true) ||
                    !in.number(L1("begin"), p.begin, true) || !in.number(L1("end"), p.end, true) ||
                    !in.boolean(L1("performing"), p.performing) ||
                    !in.boolean(L1("vital"), p.vital) || !in.boolean(L1("vitalHold"), p.vitalHold))
                    return false;
                if (p.name.empty())
                    return in.errorAtAttribute(u"name", QStringLiteral("the phase name is empty"));
                const float last = out.phases.empty() ? 0.0f : out.phases.back().end;
                if (!(p.begin >= last - 1e-6f))
                    return in.errorAtAttribute(
                        u"begin", QStringLiteral("phase '%1' begins at %2, before %3 where the "
                                                 "phase before it ends (or before 0); phases "
                                                 "are listed in time order and do not overlap")
                                      .arg(str(p.name))
                                      .arg(double(p.begin))
                                      .arg(double(last)));
                if (!(p.end >= p.begin))
                    return in.errorAtAttribute(u"end", QStringLiteral("phase '%1' ends before it "
                                                                      "begins")
                                                           .arg(str(p.name)));
                if (p.end > out.duration + 1e-5f)
                    return in.errorAtAttribute(
                        u"end", QStringLiteral("phase '%1' ends at %2, after the duration %3")
                                    .arg(str(p.name))
                                    .arg(double(p.end))
                                    .arg(double(out.duration)));
                if (places) places->phases.push_back(placeOf(in, in.elementOffset()));
                out.phases.push_back(std::move(p));
                if (!in.endEmpty()) return false;
            }
            if (in.failed()) return false;
        } else if (in.name() == u"Channel") {
            if (headOnly) return true;
            if (out.rotations.size() + out.translations.size() >= 100000)
                return in.errorAtElement(QStringLiteral("an animation has at most 100000 "
                                                        "channels"));
            std::string joint, type;
            if (!in.allowAttributes({L1("joint"), L1("type")}) ||
                !in.string(L1("joint"), joint, true) || !in.string(L1("type"), type, true))
                return false;
            const bool rotation = type == "rotation";
            if (!rotation && type != "translation")
                return in.errorAtAttribute(u"type", QStringLiteral("type=\"%1\" is not a channel "
                                                                   "type; write \"rotation\" or "
                                                                   "\"translation\"")
                                                        .arg(str(type)));
            const qint64 channelAt = in.elementOffset();
            if (!(rotation ? rotationJoints : translationJoints).insert(joint).second)
                return in.errorAtElement(QStringLiteral("joint '%1' has a second %2 channel; "
                                                        "merge them into one")
                                             .arg(str(joint), str(type)));
            const int arity = rotation ? 5 : 4;
            const char *layout = rotation ? "t w x y z" : "t x y z";
            std::vector<float> times, values;
            std::vector<qint64> rows;
            qsizetype count = 0;
            if (!in.readTokens(
                    [&](qsizetype i, std::string_view t, qint64 at) {
                        float v = 0;
                        if (!in.toFloat(t, at, v, i % arity ? "a key value" : "a keytime"))
                            return false;
                        if (i % arity == 0) {
                            if (!times.empty() && !(v > times.back()))
                                return in.error(at, QStringLiteral("keytime %1 does not come "
                                                                   "after %2; keytimes must "
                                                                   "ascend")
                                                        .arg(double(v))
                                                        .arg(double(times.back())));
                            times.push_back(v);
                            rows.push_back(at);
                        } else {
                            values.push_back(v);
                        }
                        return true;
                    },
                    count))
                return false;
            if (count % arity != 0)
                return in.error(rows.empty() ? channelAt : rows.back(),
                                QStringLiteral("the channel holds %1 numbers, not a multiple of "
                                               "%2; each key is a row '%3'")
                                    .arg(count)
                                    .arg(arity)
                                    .arg(QLatin1StringView(layout)));
            if (times.empty())
                return in.error(channelAt,
                                QStringLiteral("the %1 channel of '%2' has no keys; "
                                               "give at least one row '%3'")
                                    .arg(str(type), str(joint), QLatin1StringView(layout)));
            if (rotation) {
                anim::RotationTrack track;
                track.joint = joint;
                track.times = std::move(times);
                for (size_t k = 0; k < track.times.size(); ++k) {
                    const float *v = &values[4 * k];
                    const glm::quat q(v[0], v[1], v[2], v[3]);
                    const float n =
                        std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2] + v[3] * v[3]);
                    if (std::abs(n - 1.0f) > 1e-3f)
                        return in.error(rows[k], QStringLiteral("the rotation of this key is not "
                                                                "a unit quaternion (w x y z, "
                                                                "length %1); normalize it")
                                                     .arg(double(n)));
                    track.values.push_back(q);
                }
                out.rotations.push_back(std::move(track));
                if (places) places->rotations.push_back(placeOf(in, channelAt));
            } else {
                anim::TranslationTrack track;
                track.joint = joint;
                track.times = std::move(times);
                for (size_t k = 0; k < track.times.size(); ++k)
                    track.values.emplace_back(values[3 * k], values[3 * k + 1], values[3 * k + 2]);
                out.translations.push_back(std::move(track));
                if (places) places->translations.push_back(placeOf(in, channelAt));
            }
        } else {
            return in.unknownElement(L1("Animation"), "<Phases> and <Channel>");
        }
    }
    if (!in.finish()) return false;
    if (const std::string e = out.validate(); !e.empty()) return in.error(rootOffset, str(e));
    return true;
}

// --- Gestures file -----------------------------------------------------------------------

bool parseCatalogImpl(const QByteArray &xml, const QString &fileName, anim::GestureCatalog &out,
                      CatalogPlaces *places, FormatErrors &errors)
{
    XmlInput in(xml, fileName, errors);
    out = {};
    CatalogPlaces local;
    CatalogPlaces &at = places ? *places : local;
    const bool lenient = at.lenient;
    at = {};
    at.lenient = lenient;
    if (!in.readRoot(L1("Gestures")) ||
        !in.allowAttributes({L1("version"), L1("model"), L1("secondary")}) ||
        !in.string(L1("model"), out.model, false) ||
        !in.string(L1("secondary"), out.secondary, false))
        return false;
    at.root = placeOf(in, in.elementOffset());
    at.secondary = placeOf(in, in.attributeOffset(u"secondary"));
    at.model = placeOf(in, in.attributeOffset(u"model"));
    std::unordered_set<std::string> gestureNames;
    while (in.nextChild()) {
        if (in.name() != u"Gesture") return in.unknownElement(L1("Gestures"), "<Gesture>");
        const qint64 gestureAt = in.elementOffset();
        anim::GestureDefinition g;
        std::string type;
        if (!in.allowAttributes({L1("name"), L1("type")}) || !in.string(L1("name"), g.name, true) ||
            !in.string(L1("type"), type, false))
            return false;
        if (g.name.empty())
            return in.errorAtAttribute(u"name", QStringLiteral("the gesture name is empty"));
        const Place namePlace = placeOf(in, in.attributeOffset(u"name"));
        if (!gestureNames.insert(g.name).second && !lenient)
            return in.errorAtAttribute(u"name", QStringLiteral("gesture '%1' is defined twice; "
                                                               "gesture names must be unique")
                                                    .arg(str(g.name)));
        if (in.has(L1("type"))) {
            if (type == "posture")
                g.type = anim::MotionType::Posture;
            else if (type == "culmination")
                g.type = anim::MotionType::Culmination;
            else if (type == "motion")
                g.type = anim::MotionType::Motion;
            else
                return in.errorAtAttribute(u"type", QStringLiteral("type=\"%1\" is not a motion "
                                                                   "type; write \"posture\", "
                                                                   "\"culmination\" or "
                                                                   "\"motion\"")
                                                        .arg(str(type)));
        }
        std::vector<qint64> sampleAt, positionAt;
        std::vector<Place> samplePlaces, adverbPlaces, maxPlaces, defaultPlaces;
        bool seenDoc = false;
        while (in.nextChild()) {
            if (in.name() == u"Doc") {
                if (seenDoc) return in.errorAtElement(QStringLiteral("a gesture has one <Doc>"));
                seenDoc = true;
                if (!in.allowAttributes({}) || !in.readText(g.doc)) return false;
            } else if (in.name() == u"Adverb") {
                if (g.adverbs.size() >= 100)
                    return in.errorAtElement(QStringLiteral("a gesture has at most 100 adverbs"));
                anim::AdverbDimension a;
                if (!in.allowAttributes({L1("name"), L1("min"), L1("max"), L1("default")}) ||
                    !in.string(L1("name"), a.name, true) || !in.number(L1("min"), a.min, true) ||
                    !in.number(L1("max"), a.max, true))
                    return false;
                a.defaultValue = a.min;
                if (!in.number(L1("default"), a.defaultValue, false)) return false;
                if (a.name.empty())
                    return in.errorAtAttribute(u"name", QStringLiteral("the adverb name is empty"));
                for (const anim::AdverbDimension &o : g.adverbs)
                    if (o.name == a.name)
                        return in.errorAtAttribute(u"name", QStringLiteral("adverb '%1' is "
                                                                           "defined twice")
                                                                .arg(str(a.name)));
                if (!(a.max > a.min) && !lenient)
                    return in.errorAtAttribute(u"max", QStringLiteral("max must be greater than "
                                                                      "min"));
                if ((a.defaultValue < a.min || a.defaultValue > a.max) && !lenient)
                    return in.errorAtAttribute(u"default", QStringLiteral("the default must lie "
                                                                          "between min and max"));
                adverbPlaces.push_back(placeOf(in, in.elementOffset()));
                maxPlaces.push_back(placeOf(in, in.attributeOffset(u"max")));
                defaultPlaces.push_back(placeOf(in, in.attributeOffset(u"default")));
                g.adverbs.push_back(std::move(a));
                if (!in.endEmpty()) return false;
            } else if (in.name() == u"Sample") {
                if (g.samples.size() >= 10000)
                    return in.errorAtElement(QStringLiteral("a gesture has at most 10000 "
                                                            "samples"));
                anim::GestureSample s;
                if (!in.allowAttributes({L1("animation"), L1("position")}) ||
                    !in.string(L1("animation"), s.animation, true) ||
                    !in.vector(L1("position"), s.position, false))
                    return false;
                if (s.animation.empty())
                    return in.errorAtAttribute(u"animation", QStringLiteral("the animation file "
                                                                            "name is empty"));
                sampleAt.push_back(in.elementOffset());
                positionAt.push_back(in.attributeOffset(u"position"));
                samplePlaces.push_back(placeOf(in, in.attributeOffset(u"animation")));
                g.samples.push_back(std::move(s));
                if (!in.endEmpty()) return false;
            } else {
                return in.unknownElement(L1("Gesture"), "<Doc>, <Adverb> and <Sample>");
            }
        }
        if (in.failed()) return false;
        if (g.samples.empty())
            return in.error(gestureAt, QStringLiteral("gesture '%1' has no samples; add a "
                                                      "<Sample animation=\"...\"/>")
                                           .arg(str(g.name)));
        for (size_t s = 0; s < g.samples.size(); ++s) {
            const std::vector<float> &p = g.samples[s].position;
            if (p.size() != g.adverbs.size())
                return in.error(positionAt[s], QStringLiteral("the position has %1 coordinates "
                                                              "but the gesture has %2 adverbs; "
                                                              "give one per adverb, in order")
                                                   .arg(p.size())
                                                   .arg(g.adverbs.size()));
            if (lenient) continue;
            for (size_t d = 0; d < p.size(); ++d)
                if (p[d] < g.adverbs[d].min || p[d] > g.adverbs[d].max)
                    return in.error(positionAt[s], QStringLiteral("coordinate %1 ('%2') lies "
                                                                  "outside the adverb's range "
                                                                  "[%3, %4]")
                                                       .arg(d + 1)
                                                       .arg(str(g.adverbs[d].name))
                                                       .arg(double(g.adverbs[d].min))
                                                       .arg(double(g.adverbs[d].max)));
            for (size_t o = 0; o < s; ++o)
                if (g.samples[o].position == p)
                    return in.error(sampleAt[s], QStringLiteral("this sample sits at the same "
                                                                "position as '%1'; samples need "
                                                                "distinct positions")
                                                     .arg(str(g.samples[o].animation)));
        }
        at.gestures.push_back(placeOf(in, gestureAt));
        at.samples.push_back(std::move(samplePlaces));
        at.gestureNames.push_back(namePlace);
        at.adverbs.push_back(std::move(adverbPlaces));
        at.adverbMax.push_back(std::move(maxPlaces));
        at.adverbDefault.push_back(std::move(defaultPlaces));
        std::vector<Place> elements, positions;
        for (size_t s = 0; s < sampleAt.size(); ++s) {
            elements.push_back(placeOf(in, sampleAt[s]));
            positions.push_back(placeOf(in, positionAt[s]));
        }
        at.sampleElements.push_back(std::move(elements));
        at.positions.push_back(std::move(positions));
        out.gestures.push_back(std::move(g));
        if (out.gestures.size() > 100000)
            return in.error(gestureAt, QStringLiteral("a gestures file has at most 100000 "
                                                      "gestures"));
    }
    if (!in.finish()) return false;
    return true;
}

} // namespace detail

bool parseAnimation(const QByteArray &xml, const QString &fileName, anim::Clip &out,
                    FormatErrors &errors)
{
    return parseAnimationImpl(xml, fileName, out, nullptr, errors);
}

bool parseCatalog(const QByteArray &xml, const QString &fileName, anim::GestureCatalog &out,
                  FormatErrors &errors)
{
    return parseCatalogImpl(xml, fileName, out, nullptr, errors);
}

QByteArray serializeAnimation(const anim::Clip &clip)
{
    QByteArray out;
    QXmlStreamWriter w(&out);
    startDocument(w);
    w.writeStartElement(QStringLiteral("Animation"));
    w.writeAttribute(QStringLiteral("version"), QStringLiteral("1"));
    if (!clip.name.empty()) w.writeAttribute(QStringLiteral("name"), str(clip.name));
    w.writeAttribute(QStringLiteral("duration"), num(clip.duration));
    if (!clip.phases.empty()) {
        w.writeStartElement(QStringLiteral("Phases"));
        for (const anim::Phase &p : clip.phases) {
            w.writeEmptyElement(QStringLiteral("Phase"));
            w.writeAttribute(QStringLiteral("name"), str(p.name));
            w.writeAttribute(QStringLiteral("begin"), num(p.begin));
            w.writeAttribute(QStringLiteral("end"), num(p.end));
            if (p.performing)
                w.writeAttribute(QStringLiteral("performing"), QStringLiteral("true"));
            if (p.vital) w.writeAttribute(QStringLiteral("vital"), QStringLiteral("true"));
            if (p.vitalHold) w.writeAttribute(QStringLiteral("vitalHold"), QStringLiteral("true"));
        }
        w.writeEndElement();
    }
    for (const anim::RotationTrack &t : clip.rotations) {
        w.writeStartElement(QStringLiteral("Channel"));
        w.writeAttribute(QStringLiteral("joint"), str(t.joint));
        w.writeAttribute(QStringLiteral("type"), QStringLiteral("rotation"));
        writeRows(w, 1, std::min(t.times.size(), t.values.size()), [&t](size_t i) {
            const glm::quat &q = t.values[i];
            const float v[5] = {t.times[i], q.w, q.x, q.y, q.z};
            return nums(v, 5);
        });
        w.writeEndElement();
    }
    for (const anim::TranslationTrack &t : clip.translations) {
        w.writeStartElement(QStringLiteral("Channel"));
        w.writeAttribute(QStringLiteral("joint"), str(t.joint));
        w.writeAttribute(QStringLiteral("type"), QStringLiteral("translation"));
        writeRows(w, 1, std::min(t.times.size(), t.values.size()), [&t](size_t i) {
            const float v[4] = {t.times[i], t.values[i].x, t.values[i].y, t.values[i].z};
            return nums(v, 4);
        });
        w.writeEndElement();
    }
    w.writeEndElement();
    w.writeEndDocument();
    return out;
}

QByteArray serializeCatalog(const anim::GestureCatalog &catalog)
{
    QByteArray out;
    QXmlStreamWriter w(&out);
    startDocument(w);
    w.writeStartElement(QStringLiteral("Gestures"));
    w.writeAttribute(QStringLiteral("version"), QStringLiteral("1"));
    if (!catalog.model.empty()) w.writeAttribute(QStringLiteral("model"), str(catalog.model));
    if (!catalog.secondary.empty())
        w.writeAttribute(QStringLiteral("secondary"), str(catalog.secondary));
    for (const anim::GestureDefinition &g : catalog.gestures) {
        w.writeStartElement(QStringLiteral("Gesture"));
        w.writeAttribute(QStringLiteral("name"), str(g.name));
        w.writeAttribute(QStringLiteral("type"), QString::fromLatin1(anim::motionTypeName(g.type)));
        if (!g.doc.empty()) w.writeTextElement(QStringLiteral("Doc"), str(g.doc));
        for (const anim::AdverbDimension &a : g.adverbs) {
            w.writeEmptyElement(QStringLiteral("Adverb"));
            w.writeAttribute(QStringLiteral("name"), str(a.name));
            w.writeAttribute(QStringLiteral("min"), num(a.min));
            w.writeAttribute(QStringLiteral("max"), num(a.max));
            w.writeAttribute(QStringLiteral("default"), num(a.defaultValue));
        }
        for (const anim::GestureSample &s : g.samples) {
            w.writeEmptyElement(QStringLiteral("Sample"));
            w.writeAttribute(QStringLiteral("animation"), str(s.animation));
            if (!s.position.empty())
                w.writeAttribute(QStringLiteral("position"),
                                 nums(s.position.data(), int(s.position.size())));
        }
        w.writeEndElement();
    }
    w.writeEndElement();
    w.writeEndDocument();
    return out;
}

bool readAnimation(const QString &path, anim::Clip &out, FormatErrors &errors)
{
    QByteArray xml;
    return readFileBytes(path, xml, errors) && parseAnimationImpl(xml, path, out, nullptr, errors);
}

bool writeAnimation(const QString &path, const anim::Clip &clip, FormatErrors &errors)
{
    return saveFileBytes(path, serializeAnimation(clip), errors);
}

bool writeCatalog(const QString &path, const anim::GestureCatalog &catalog, FormatErrors &errors)
{
    return saveFileBytes(path, serializeCatalog(catalog), errors);
}

namespace {

/// The name, duration and phases of an animation file, read no further than they go (unless
/// the head text misleads: then the whole file).
bool readHead(const QString &file, anim::Clip &clip, AnimationPlaces &at, FormatErrors &errors)
{
    QByteArray bytes;
    bool whole = false;
    FormatErrors headErrors;
    if (!readAnimationHead(file, bytes, errors, whole)) return false;
    if (parseAnimationImpl(bytes, file, clip, &at, headErrors, true)) return true;
    if (whole) {
        errors += headErrors;
        return false;
    }
    // It ended before the phases did ("<Channel" in a comment, say): the whole file.
    return readFileBytes(file, bytes, errors) &&
           parseAnimationImpl(bytes, file, clip, &at, errors, true);
}

bool readCatalogImpl(const QString &path, anim::GestureCatalog &out, FormatErrors &errors,
                     const anim::Skeleton *skeleton, bool headsOnly)
{
    QByteArray xml;
    CatalogPlaces places;
    if (!readFileBytes(path, xml, errors) || !parseCatalogImpl(xml, path, out, &places, errors))
        return false;
    const QDir dir = QFileInfo(path).dir();
    QHash<QString, int> loaded; // animation attribute -> clip, -1 when it failed
    bool ok = true;
    auto load = [&](const std::string &animation, const Place &from) -> int {
        const QString name = str(animation);
        if (const auto it = loaded.constFind(name); it != loaded.constEnd()) return *it;
        int index = -1;
        const QString file = QDir::cleanPath(dir.filePath(name)); // opened as checked
        QString target;
        QByteArray bytes;
        anim::Clip clip;
        AnimationPlaces at;
        if (!staysInside(dir, name, &target)) {
            errors.append({path, from.line, from.column,
                           QStringLiteral("animation file '%1' points to %2, outside the gestures "
                                          "file's folder; the files a character names stay in "
                                          "its folder (or below), and nothing outside is opened")
                               .arg(name, target)});
        } else if (!QFileInfo(file).isFile()) {
            errors.append({path, from.line, from.column,
                           QStringLiteral("animation file '%1' does not exist; animation files "
                                          "are named relative to the gestures file")
                               .arg(name)});
        } else if (headsOnly ? readHead(file, clip, at, errors)
                             : readFileBytes(file, bytes, errors) &&
                                   parseAnimationImpl(bytes, file, clip, &at, errors)) {
            clip.name = animation;
            bool bound = true;
            if (skeleton) {
                clip.bind(*skeleton);
                auto unknown = [&](const std::string &joint, const Place &p) {
                    errors.append({file, p.line, p.column,
                                   QStringLiteral("joint '%1' is not in the model's skeleton; "
                                                  "rename the channel or remove it")
                                       .arg(str(joint))});
                    bound = false;
                };
                for (size_t i = 0; i < clip.rotations.size(); ++i)
                    if (clip.rotations[i].jointIndex < 0)
                        unknown(clip.rotations[i].joint, at.rotations[i]);
                for (size_t i = 0; i < clip.translations.size(); ++i)
                    if (clip.translations[i].jointIndex < 0)
                        unknown(clip.translations[i].joint, at.translations[i]);
            }
            if (bound) {
                index = int(out.clips.size());
                out.clips.push_back(std::move(clip));
            }
        }
        if (index < 0) ok = false;
        loaded.insert(name, index);
        return index;
    };
    for (size_t g = 0; g < out.gestures.size(); ++g)
        for (size_t s = 0; s < out.gestures[g].samples.size(); ++s) {
            anim::GestureSample &sample = out.gestures[g].samples[s];
            sample.clip = load(sample.animation, places.samples[g][s]);
        }
    if (!out.secondary.empty()) out.secondaryClip = load(out.secondary, places.secondary);
    if (!ok) return false;
    const std::string e = out.validate();
    if (e.empty()) return true;
    // Point at the gesture (and sample) the message names.
    Place where = e.rfind("the secondary motion", 0) == 0 ? places.secondary : places.root;
    for (size_t g = 0; g < out.gestures.size(); ++g) {
        const anim::GestureDefinition &def = out.gestures[g];
        const std::string prefix = "gesture '" + def.name + "'";
        if (e.rfind(prefix, 0) != 0) continue;
        where = places.gestures[g];
        for (size_t s = 0; s < def.samples.size(); ++s)
            if (e.rfind(prefix + ", sample '" + def.samples[s].animation + "'", 0) == 0) {
                where = places.samples[g][s];
                break;
            }
        break;
    }
    errors.append({path, where.line, where.column, str(e)});
    return false;
}

} // namespace

bool readCatalog(const QString &path, anim::GestureCatalog &out, FormatErrors &errors,
                 const anim::Skeleton *skeleton)
{
    return readCatalogImpl(path, out, errors, skeleton, false);
}

bool readCatalogOutline(const QString &path, anim::GestureCatalog &out, FormatErrors &errors)
{
    return readCatalogImpl(path, out, errors, nullptr, true);
}

} // namespace mpml3d::formats
