#include "formats/catalogcheck.h"

#include "formats/readfile.h"
#include "formats_p.h"
#include "xmlinput_p.h"

#include <QDir>
#include <QFileInfo>
#include <QXmlStreamReader>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

namespace mpml3d::formats {

using namespace detail;

namespace {

/// An animation file as the checks see it: read or why not.
struct ReadAnimation
{
    bool ok = false;
    anim::Clip clip;
    AnimationPlaces places;
};

QString list(const std::vector<std::string> &names)
{
    QStringList out;
    for (const std::string &n : names)
        out << QStringLiteral("'%1'").arg(str(n));
    return out.join(QStringLiteral(", "));
}

QString flagsOf(const anim::Phase &p)
{
    QStringList f;
    if (p.performing) f << QStringLiteral("performing");
    if (p.vital) f << QStringLiteral("vital");
    if (p.vitalHold) f << QStringLiteral("vitalHold");
    return f.isEmpty() ? QStringLiteral("no flags") : f.join(u' ');
}

class Checker
{
public:
    Checker(const QString &fileName, const CatalogFileReader &read)
        : m_fileName(fileName), m_read(read)
    {
    }

    CatalogIssues run(const QByteArray &xml)
    {
        FormatErrors errors;
        m_places.lenient = true;
        if (!parseCatalogImpl(xml, m_fileName, m_catalog, &m_places, errors)) {
            const FormatError e = errors.isEmpty()
                                      ? FormatError{m_fileName, 1, 1, QStringLiteral("unreadable")}
                                      : errors.constLast();
            issue(CatalogIssue::Severity::Error, QStringLiteral("catalog-format"),
                  {e.line, e.column}, e.message);
            return std::move(m_issues);
        }
        checkNames();
        for (size_t g = 0; g < m_catalog.gestures.size(); ++g)
            checkGesture(g);
        if (m_read) {
            loadModel();
            for (size_t g = 0; g < m_catalog.gestures.size(); ++g)
                checkAnimations(g);
            if (!m_catalog.secondary.empty())
                animation(m_catalog.secondary, m_places.secondary, QStringLiteral("secondary"));
        }
        std::stable_sort(
            m_issues.begin(), m_issues.end(), [](const CatalogIssue &a, const CatalogIssue &b) {
                return std::pair(a.at.line, a.at.column) < std::pair(b.at.line, b.at.column);
            });
        return std::move(m_issues);
    }

private:
    CatalogIssue &issue(CatalogIssue::Severity severity, const QString &code, const Place &at,
                        const QString &message)
    {
        m_issues.append({severity, code, {m_fileName, at.line, at.column, message}, {}});
        return m_issues.last();
    }
    CatalogIssue &error(const QString &code, const Place &at, const QString &message)
    {
        return issue(CatalogIssue::Severity::Error, code, at, message);
    }

    QString gestureName(size_t g) const { return str(m_catalog.gestures[g].name); }

    void checkNames()
    {
        const auto &gestures = m_catalog.gestures;
        for (size_t g = 0; g < gestures.size(); ++g)
            for (size_t o = 0; o < g; ++o)
                if (anim::sameGestureName(gestures[o].name, gestures[g].name)) {
                    const Place first = m_places.gestureNames[o];
                    error(QStringLiteral("catalog-duplicate-gesture"), m_places.gestureNames[g],
                          QStringLiteral("gesture '%1' is defined twice (first as '%2' on line "
                                         "%3; names are compared ignoring case): a script "
                                         "could not tell them apart; rename one of them")
                              .arg(gestureName(g), gestureName(o))
                              .arg(first.line))
                        .related.append(
                            {m_fileName, first.line, first.column,
                             QStringLiteral("gesture '%1' is defined here").arg(gestureName(o))});
                    break;
                }
    }

    void checkGesture(size_t g)
    {
        const anim::GestureDefinition &def = m_catalog.gestures[g];
        std::vector<bool> usable(def.adverbs.size(), false);
        for (size_t d = 0; d < def.adverbs.size(); ++d) {
            const anim::AdverbDimension &a = def.adverbs[d];
            if (!(a.max > a.min)) {
                error(QStringLiteral("catalog-adverb-range"), m_places.adverbMax[g][d],
                      QStringLiteral("adverb '%1' of gesture '%2' has min %3 and max %4: max "
                                     "must be greater than min; widen the range")
                          .arg(str(a.name), gestureName(g))
                          .arg(double(a.min))
                          .arg(double(a.max)));
                continue;
            }
            usable[d] = true;
            if (a.defaultValue < a.min || a.defaultValue > a.max)
                error(QStringLiteral("catalog-adverb-default"), m_places.adverbDefault[g][d],
                      QStringLiteral("the default %1 of adverb '%2' lies outside its range "
                                     "[%3, %4]; give a default between min and max")
                          .arg(double(a.defaultValue))
                          .arg(str(a.name))
                          .arg(double(a.min))
                          .arg(double(a.max)));
        }
        checkScale(g, usable);
        // Positions normalised to the ranges (as the engine weighs samples); only where
        // every coordinate lies in a usable range.
        std::vector<std::vector<float>> normalised(def.samples.size());
        for (size_t s = 0; s < def.samples.size(); ++s) {
            const std::vector<float> &p = def.samples[s].position;
            bool inside = true;
            for (size_t d = 0; d < p.size() && d < def.adverbs.size(); ++d) {
                const anim::AdverbDimension &a = def.adverbs[d];
                if (!usable[d]) {
                    inside = false;
                    continue;
                }
                if (std::isfinite(p[d]) && p[d] >= a.min && p[d] <= a.max) {
                    normalised[s].push_back((p[d] - a.min) / (a.max - a.min));
                    continue;
                }
                inside = false;
                error(QStringLiteral("catalog-sample-outside"), m_places.positions[g][s],
                      QStringLiteral("coordinate %1 ('%2') of sample '%3' is %4, outside the "
                                     "adverb's range [%5, %6]; move the sample into the range "
                                     "or widen it")
                          .arg(d + 1)
                          .arg(str(a.name), str(def.samples[s].animation))
                          .arg(double(p[d]))
                          .arg(double(a.min))
                          .arg(double(a.max)));
            }
            if (!inside) normalised[s].clear();
        }
        for (size_t s = 0; s < def.samples.size(); ++s)
            for (size_t o = 0; o < s; ++o) {
                const anim::GestureSample &a = def.samples[o], &b = def.samples[s];
                const Place first = m_places.sampleElements[g][o];
                if (a.position == b.position) {
                    error(QStringLiteral("catalog-sample-duplicate"), m_places.positions[g][s],
                          QStringLiteral("sample '%1' sits at the same position as sample '%2' "
                                         "(line %3): the engine cannot weigh them apart; move "
                                         "one of them")
                              .arg(str(b.animation), str(a.animation))
                              .arg(first.line))
                        .related.append(
                            {m_fileName, first.line, first.column,
                             QStringLiteral("sample '%1' is here").arg(str(a.animation))});
                    break;
                }
                if (normalised[s].empty() || normalised[o].empty()) continue;
                float d2 = 0;
                for (size_t d = 0; d < normalised[s].size(); ++d)
                    d2 += (normalised[s][d] - normalised[o][d]) *
                          (normalised[s][d] - normalised[o][d]);
                if (std::sqrt(d2) < kCloseSamples) {
                    issue(CatalogIssue::Severity::Warning, QStringLiteral("catalog-sample-close"),
                          m_places.positions[g][s],
                          QStringLiteral("sample '%1' lies %2 from sample '%3' (line %4) on the "
                                         "adverb axes normalised to their ranges, closer than "
                                         "%5: between them the blend swings from one to the "
                                         "other; move them apart or keep one")
                              .arg(str(b.animation))
                              .arg(double(std::sqrt(d2)), 0, 'g', 3)
                              .arg(str(a.animation))
                              .arg(first.line)
                              .arg(double(kCloseSamples)))
                        .related.append(
                            {m_fileName, first.line, first.column,
                             QStringLiteral("sample '%1' is here").arg(str(a.animation))});
                    break;
                }
            }
    }

    void checkScale(size_t g, const std::vector<bool> &usable)
    {
        const anim::GestureDefinition &def = m_catalog.gestures[g];
        int narrow = -1, wide = -1;
        for (size_t d = 0; d < def.adverbs.size(); ++d) {
            if (!usable[d]) continue;
            const float w = def.adverbs[d].max - def.adverbs[d].min;
            if (narrow < 0 || w < def.adverbs[size_t(narrow)].max - def.adverbs[size_t(narrow)].min)
                narrow = int(d);
            if (wide < 0 || w > def.adverbs[size_t(wide)].max - def.adverbs[size_t(wide)].min)
                wide = int(d);
        }
        if (narrow < 0 || narrow == wide) return;
        const anim::AdverbDimension &n = def.adverbs[size_t(narrow)],
                                    &w = def.adverbs[size_t(wide)];
        const double ratio = (double(w.max) - w.min) / (double(n.max) - n.min);
        if (!(ratio >= double(kAdverbScaleRatio))) return;
        issue(CatalogIssue::Severity::Warning, QStringLiteral("catalog-adverb-scale"),
              m_places.adverbs[g][size_t(wide)],
              QStringLiteral("the range of adverb '%1' [%2, %3] is %4 times as wide as that of "
                             "'%5' [%6, %7]: distances between samples are taken on axes "
                             "normalised to their ranges, so '%1' does not dominate the blend, "
                             "but positions typed as raw values are %4 times coarser on '%5'; "
                             "give the adverbs comparable ranges (such as 0 to 1) if this is "
                             "not intended")
                  .arg(str(w.name))
                  .arg(double(w.min))
                  .arg(double(w.max))
                  .arg(ratio, 0, 'g', 3)
                  .arg(str(n.name))
                  .arg(double(n.min))
                  .arg(double(n.max)));
    }

    void loadModel()
    {
        if (m_catalog.model.empty()) return;
        const QString name = str(m_catalog.model);
        QByteArray bytes;
        QString why;
        bool missing = false;
        if (!m_read(name, bytes, &why, &missing)) {
            error(QStringLiteral("catalog-model"), m_places.model,
                  QStringLiteral("the model file '%1' %2; the animations' joints go unchecked")
                      .arg(name, why));
            return;
        }
        FormatErrors errors;
        anim::Model model;
        std::vector<MeshRef> meshes;
        if (!parseModelImpl(bytes, name, model, meshes, errors)) {
            const FormatError e = errors.isEmpty() ? FormatError{} : errors.constLast();
            error(QStringLiteral("catalog-model"), m_places.model,
                  QStringLiteral("the model file '%1' does not read (line %2, column %3: %4)")
                      .arg(name)
                      .arg(e.line)
                      .arg(e.column)
                      .arg(e.message))
                .related.append(e);
            return;
        }
        m_joints.clear();
        for (const anim::Joint &j : model.skeleton.joints())
            m_joints.insert(j.name);
        m_hasModel = true;
    }

    /// The animation file `name`, read once; its problems reported at `at` (the attribute
    /// that names it) the first time.
    const ReadAnimation &animation(const std::string &name, const Place &at, const QString &role)
    {
        const auto found = m_animations.find(name);
        if (found != m_animations.end()) return found->second;
        ReadAnimation &r = m_animations[name];
        const QString file = str(name);
        QByteArray bytes;
        QString why;
        bool missing = false;
        if (!m_read(file, bytes, &why, &missing)) {
            error(missing ? QStringLiteral("catalog-missing-animation")
                          : QStringLiteral("catalog-animation-format"),
                  at, QStringLiteral("the %1 animation file '%2' %3").arg(role, file, why));
            return r;
        }
        FormatErrors errors;
        if (!parseAnimationImpl(bytes, file, r.clip, &r.places, errors)) {
            const FormatError e = errors.isEmpty() ? FormatError{} : errors.constLast();
            error(QStringLiteral("catalog-animation-format"), at,
                  QStringLiteral("the animation file '%1' does not read (line %2, column %3: %4)")
                      .arg(file)
                      .arg(e.line)
                      .arg(e.column)
                      .arg(e.message))
                .related.append(e);
            return r;
        }
        r.ok = true;
        if (!m_hasModel) return r;
        // Channels of joints the model does not have: the catalog would not load.
        auto unknown = [&](const std::string &joint, const Place &p) {
            if (m_joints.count(joint)) return;
            error(QStringLiteral("catalog-animation-joints"), at,
                  QStringLiteral("the animation file '%1' animates joint '%2' (line %3), which "
                                 "the model '%4' does not have; rename the channel or remove it")
                      .arg(file, str(joint))
                      .arg(p.line)
                      .arg(str(m_catalog.model)))
                .related.append({file, p.line, p.column,
                                 QStringLiteral("the channel of joint '%1'").arg(str(joint))});
        };
        for (size_t i = 0; i < r.clip.rotations.size(); ++i)
            unknown(r.clip.rotations[i].joint, r.places.rotations[i]);
        for (size_t i = 0; i < r.clip.translations.size(); ++i)
            unknown(r.clip.translations[i].joint, r.places.translations[i]);
        return r;
    }

    /// Whether two clips align as the engine needs: the same phases (names, flags) and
    /// boundaries.
    static bool align(const anim::Clip &a, const anim::Clip &b)
    {
        if (a.phases.size() != b.phases.size()) return false;
        for (size_t i = 0; i < a.phases.size(); ++i) {
            const anim::Phase &p = a.phases[i], &q = b.phases[i];
            if (p.name != q.name || p.performing != q.performing || p.vital != q.vital ||
                p.vitalHold != q.vitalHold)
                return false;
        }
        return a.keytimes().size() == b.keytimes().size();
    }

    void checkAnimations(size_t g)
    {
        const anim::GestureDefinition &def = m_catalog.gestures[g];
        std::vector<std::pair<size_t, const anim::Clip *>> read;
        for (size_t s = 0; s < def.samples.size(); ++s) {
            const ReadAnimation &r = animation(def.samples[s].animation, m_places.samples[g][s],
                                               QStringLiteral("sample's"));
            if (r.ok) read.emplace_back(s, &r.clip);
        }
        // The samples are compared with the one most others align with (the first of those
        // on a tie): one sample that differs is the one reported.
        size_t reference = 0, best = 0;
        for (size_t i = 0; i < read.size(); ++i) {
            size_t n = 0;
            for (size_t j = 0; j < read.size(); ++j)
                n += align(*read[i].second, *read[j].second);
            if (n > best) {
                best = n;
                reference = i;
            }
        }
        for (size_t i = 0; i < read.size(); ++i)
            if (i != reference)
                comparePhases(def, read[reference].first, *read[reference].second, read[i].first,
                              *read[i].second, m_places.samples[g][read[i].first]);
    }

    void comparePhases(const anim::GestureDefinition &def, size_t reference, const anim::Clip &a,
                       size_t sample, const anim::Clip &b, const Place &at)
    {
        std::vector<std::string> names, theirs;
        for (const anim::Phase &p : a.phases)
            theirs.push_back(p.name);
        for (const anim::Phase &p : b.phases)
            names.push_back(p.name);
        const QString file = str(def.samples[sample].animation);
        const QString other = str(def.samples[reference].animation);
        const QString aligned = QStringLiteral("the samples of a gesture are aligned phase by "
                                               "phase (thesis 5.2)");
        if (names.size() != theirs.size()) {
            std::vector<std::string> lacking, extra;
            const std::multiset<std::string> mine(names.begin(), names.end()),
                first(theirs.begin(), theirs.end());
            for (const std::string &n : theirs)
                if (!mine.count(n)) lacking.push_back(n);
            for (const std::string &n : names)
                if (!first.count(n)) extra.push_back(n);
            QString what = QStringLiteral("sample '%1' has %2 phases, sample '%3' %4")
                               .arg(file)
                               .arg(names.size())
                               .arg(other)
                               .arg(theirs.size());
            if (!lacking.empty()) what += QStringLiteral("; it lacks %1").arg(list(lacking));
            if (!extra.empty()) what += QStringLiteral("; it adds %1").arg(list(extra));
            error(QStringLiteral("catalog-phase-missing"), at,
                  what + QStringLiteral("; %1: give it the same phases").arg(aligned));
            return;
        }
        if (names != theirs) {
            std::vector<std::string> x = names, y = theirs;
            std::sort(x.begin(), x.end());
            std::sort(y.begin(), y.end());
            if (x == y) {
                error(QStringLiteral("catalog-phase-order"), at,
                      QStringLiteral("sample '%1' has the phases %2, sample '%3' the "
                                     "same in the order %4; %5: list them in the same order")
                          .arg(file, list(names), other, list(theirs), aligned));
                return;
            }
            size_t i = 0;
            while (names[i] == theirs[i])
                ++i;
            error(QStringLiteral("catalog-phase-names"), at,
                  QStringLiteral("phase %1 of sample '%2' is named '%3', that of sample "
                                 "'%4' '%5'; %6: name them alike")
                      .arg(i + 1)
                      .arg(file, str(names[i]), other, str(theirs[i]), aligned))
                .related.append(placeOfPhase(file, b, i));
            return;
        }
        for (size_t i = 0; i < names.size(); ++i) {
            const anim::Phase &p = b.phases[i], &q = a.phases[i];
            if (p.performing != q.performing || p.vital != q.vital || p.vitalHold != q.vitalHold) {
                error(QStringLiteral("catalog-phase-flags"), at,
                      QStringLiteral("phase '%1' of sample '%2' has %3, that of sample "
                                     "'%4' %5; the blend of the samples needs the same flags")
                          .arg(str(p.name), file, flagsOf(p), other, flagsOf(q)))
                    .related.append(placeOfPhase(file, b, i));
                return;
            }
        }
        if (a.keytimes().size() != b.keytimes().size())
            error(QStringLiteral("catalog-phase-boundaries"), at,
                  QStringLiteral("the phase boundaries of sample '%1' do not pair up with "
                                 "those of sample '%2': one of them has a gap between two "
                                 "phases (or at the start or end) that the other has not; make "
                                 "each phase begin where the one before it ends in both")
                      .arg(file, other));
    }

    FormatError placeOfPhase(const QString &file, const anim::Clip &clip, size_t i) const
    {
        for (const auto &[name, r] : m_animations)
            if (&r.clip == &clip && i < r.places.phases.size())
                return {file, r.places.phases[i].line, r.places.phases[i].column,
                        QStringLiteral("phase '%1'").arg(str(clip.phases[i].name))};
        return {file, 0, 0, QString()};
    }

    QString m_fileName;
    const CatalogFileReader &m_read;
    anim::GestureCatalog m_catalog;
    CatalogPlaces m_places;
    CatalogIssues m_issues;
    std::map<std::string, ReadAnimation> m_animations;
    std::set<std::string> m_joints;
    bool m_hasModel = false;
};

} // namespace

CatalogFileReader catalogFilesBeside(const QString &catalogPath)
{
    const QDir dir = QFileInfo(catalogPath).absoluteDir();
    return [dir](const QString &name, QByteArray &bytes, QString *why, bool *missing) {
        *missing = false;
        QString target;
        if (!staysInside(dir, name, &target)) {
            *missing = true; // not there for the catalog: nothing outside is opened
            *why = QStringLiteral("points to %1, outside the gestures file's folder; the files "
                                  "a character names stay in its folder (or below)")
                       .arg(target);
            return false;
        }
        const QString path = QDir::cleanPath(dir.filePath(name));
        if (!QFileInfo(path).isFile()) {
            *missing = true;
            *why = QStringLiteral("does not exist (files are named relative to the gestures "
                                  "file, here %1)")
                       .arg(path);
            return false;
        }
        FormatErrors errors;
        if (!readFileBytes(path, bytes, errors)) {
            *why = errors.isEmpty()
                       ? QStringLiteral("cannot be read")
                       : QStringLiteral("cannot be read: %1").arg(errors.constLast().message);
            return false;
        }
        return true;
    };
}

CatalogIssues checkCatalog(const QByteArray &xml, const QString &fileName,
                           const CatalogFileReader &read)
{
    return Checker(fileName, read).run(xml);
}

CatalogIssues checkCatalogFile(const QString &path)
{
    QByteArray xml;
    FormatErrors errors;
    if (!readFileBytes(path, xml, errors)) {
        const QString why =
            errors.isEmpty() ? QStringLiteral("cannot read the file") : errors.constLast().message;
        return {{CatalogIssue::Severity::Error,
                 QStringLiteral("catalog-format"),
                 {path, 0, 0, why},
                 {}}};
    }
    return checkCatalog(xml, path, catalogFilesBeside(path));
}

bool isCatalogXml(const QByteArray &xml)
{
    QXmlStreamReader r(xml);
    while (!r.atEnd()) {
        r.readNext();
        if (r.isStartElement()) return r.name() == u"Gestures";
        if (r.hasError()) return false;
    }
    return false;
}

} // namespace mpml3d::formats
