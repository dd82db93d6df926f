// The check of a BVH file before assimp reads it: assimp's reader recurses once per joint
// and reports problems without a place, so the structure, the numbers and the sizes are
// checked here first, token by token as assimp reads them.
#include "formats_p.h"
#include "xmlinput_p.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <string_view>

namespace mpml3d::formats::detail {

namespace {

struct Token
{
    std::string_view text; ///< empty at the end of the file
    int line = 0, column = 0;
};

/// Splits as assimp's BVH reader does: at whitespace, with `{` and `}` tokens of their own
/// when they begin a token.
class Tokens
{
public:
    explicit Tokens(const QByteArray &data) : m_data(data.constData(), size_t(data.size())) {}

    Token next()
    {
        while (m_pos < m_data.size() && isSpace(m_data[m_pos]))
            advance();
        Token t{{}, m_line, m_column};
        const size_t begin = m_pos;
        while (m_pos < m_data.size() && !isSpace(m_data[m_pos])) {
            advance();
            if (m_pos - begin == 1 && (m_data[begin] == '{' || m_data[begin] == '}')) break;
        }
        t.text = m_data.substr(begin, m_pos - begin);
        return t;
    }

private:
    static bool isSpace(char c)
    {
        return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f';
    }
    void advance()
    {
        const char c = m_data[m_pos++];
        if (c == '\n') {
            ++m_line;
            m_column = 1;
        } else if ((static_cast<unsigned char>(c) & 0xc0) != 0x80) {
            ++m_column; // columns count characters, not the bytes of UTF-8 sequences
        }
    }

    std::string_view m_data;
    size_t m_pos = 0;
    int m_line = 1, m_column = 1;
};

QString quoted(const Token &t)
{
    if (t.text.empty()) return QStringLiteral("the end of the file");
    QString s = QString::fromUtf8(t.text.data(), qsizetype(std::min<size_t>(t.text.size(), 40)));
    return QStringLiteral("'%1'").arg(s);
}

class BvhCheck
{
public:
    BvhCheck(const QByteArray &data, const QString &path, FormatErrors &errors,
             QStringList *warnings)
        : m_tokens(data), m_path(path), m_errors(errors), m_warnings(warnings)
    {
    }

    bool run()
    {
        if (!expect("HIERARCHY", QStringLiteral("a BVH file begins with HIERARCHY"))) return false;
        if (!expect("ROOT", QStringLiteral("the hierarchy begins with ROOT and the root "
                                           "joint's name")))
            return false;
        if (!node(1)) return false;
        if (!expect("MOTION", QStringLiteral("the hierarchy is followed by MOTION"))) return false;
        return motion();
    }

private:
    bool fail(const Token &at, const QString &message)
    {
        m_errors.append({m_path, at.line, at.column, message});
        return false;
    }

    bool expect(std::string_view keyword, const QString &hint)
    {
        const Token t = m_tokens.next();
        if (t.text == keyword) return true;
        return fail(t, QStringLiteral("expected %1 here, found %2; %3")
                           .arg(QString::fromUtf8(keyword.data(), qsizetype(keyword.size())),
                                quoted(t), hint));
    }

    /// A number as assimp reads it, finite and at most kMaxMagnitude in size. `what()`
    /// names it in a message (called only for one).
    template<class What> bool number(const What &what, double &out, Token *where = nullptr)
    {
        const Token t = m_tokens.next();
        if (where) *where = t;
        if (t.text.empty())
            return fail(t, QStringLiteral("the file ends where %1 should be").arg(what()));
        const char *begin = t.text.data(), *end = begin + t.text.size();
        if (*begin == '+') ++begin; // assimp accepts a leading plus
        const auto [ptr, ec] = std::from_chars(begin, end, out);
        if (ec == std::errc::result_out_of_range ||
            (ec == std::errc() && ptr == end && std::isfinite(out) &&
             std::abs(out) > kMaxMagnitude))
            return fail(t, QStringLiteral("%1 is %2, too large; BVH numbers are at most %3 in "
                                          "magnitude")
                               .arg(what(), quoted(t))
                               .arg(kMaxMagnitude, 0, 'g'));
        if (ec != std::errc() || ptr != end)
            return fail(t, QStringLiteral("%1 must be a number, not %2").arg(what(), quoted(t)));
        if (!std::isfinite(out))
            return fail(
                t, QStringLiteral("%1 is %2; it must be a finite number").arg(what(), quoted(t)));
        return true;
    }

    bool node(int depth)
    {
        const Token name = m_tokens.next();
        if (name.text.empty() || name.text == "{" || name.text == "}")
            return fail(name,
                        QStringLiteral("expected the joint's name, found %1").arg(quoted(name)));
        const int index = m_joints++;
        m_names.push_back(QString::fromUtf8(name.text.data(), qsizetype(name.text.size())));
        m_channels.emplace_back();
        if (!expect("{", QStringLiteral("the joint's contents follow in braces"))) return false;
        for (;;) {
            const Token t = m_tokens.next();
            if (t.text == "OFFSET") {
                if (!offset()) return false;
            } else if (t.text == "CHANNELS") {
                if (!channels(index)) return false;
            } else if (t.text == "JOINT") {
                if (depth >= kMaxDepth)
                    return fail(t, QStringLiteral("the joints nest more than %1 deep; a "
                                                  "skeleton this deep cannot be imported")
                                       .arg(kMaxDepth));
                if (m_joints >= kMaxJoints)
                    return fail(t,
                                QStringLiteral("the file has more than %1 joints").arg(kMaxJoints));
                if (!node(depth + 1)) return false;
            } else if (t.text == "End") {
                if (!expect("Site", QStringLiteral("an end site is written End Site")) ||
                    !expect("{", QStringLiteral("the end site's OFFSET follows in braces")))
                    return false;
                for (;;) {
                    const Token s = m_tokens.next();
                    if (s.text == "}") break;
                    if (s.text != "OFFSET")
                        return fail(s, QStringLiteral("expected OFFSET or } in the end site, "
                                                      "found %1")
                                           .arg(quoted(s)));
                    if (!offset()) return false;
                }
            } else if (t.text == "}") {
                return true;
            } else {
                return fail(t, QStringLiteral("expected OFFSET, CHANNELS, JOINT, End Site or } "
                                              "in joint '%1', found %2")
                                   .arg(m_names[size_t(index)], quoted(t)));
            }
        }
    }

    bool offset()
    {
        double v = 0;
        for (const char *axis : {"x", "y", "z"})
            if (!number(
                    [axis] {
                        return QStringLiteral("the offset's %1").arg(QLatin1StringView(axis));
                    },
                    v))
                return false;
        return true;
    }

    bool channels(int joint)
    {
        double count = 0;
        Token at;
        if (!number([] { return QStringLiteral("the number of channels"); }, count, &at))
            return false;
        if (count != std::floor(count) || count < 0 || count > 6)
            return fail(at, QStringLiteral("a joint has 0 to 6 channels, not %1").arg(quoted(at)));
        static constexpr std::string_view kNames[] = {"Xposition", "Yposition", "Zposition",
                                                      "Xrotation", "Yrotation", "Zrotation"};
        for (int i = 0; i < int(count); ++i) {
            const Token t = m_tokens.next();
            if (std::find(std::begin(kNames), std::end(kNames), t.text) == std::end(kNames))
                return fail(t, QStringLiteral("expected a channel (Xposition, Yposition, "
                                              "Zposition, Xrotation, Yrotation or Zrotation), "
                                              "found %1")
                                   .arg(quoted(t)));
            m_channels[size_t(joint)].push_back(
                QString::fromUtf8(t.text.data(), qsizetype(t.text.size())));
        }
        return true;
    }

    bool motion()
    {
        if (!expect("Frames:", QStringLiteral("the motion begins with Frames: and the number "
                                              "of frames")))
            return false;
        double frames = 0;
        Token framesAt;
        if (!number([] { return QStringLiteral("the number of frames"); }, frames, &framesAt))
            return false;
        if (frames != std::floor(frames) || frames < 1)
            return fail(framesAt, QStringLiteral("the number of frames must be a whole number of "
                                                 "at least 1, not %1")
                                      .arg(quoted(framesAt)));
        if (frames * m_joints > double(kMaxNumbers))
            return fail(framesAt, QStringLiteral("%1 frames of %2 joints are more than %3 keys; "
                                                 "split the file")
                                      .arg(quoted(framesAt))
                                      .arg(m_joints)
                                      .arg(kMaxNumbers));
        if (!expect("Frame", QStringLiteral("the number of frames is followed by Frame Time:")) ||
            !expect("Time:", QStringLiteral("the number of frames is followed by Frame Time:")))
            return false;
        double frameTime = 0;
        Token timeAt;
        if (!number([] { return QStringLiteral("the frame time"); }, frameTime, &timeAt))
            return false;
        if (!(frameTime > 0))
            return fail(timeAt, QStringLiteral("the frame time is %1 seconds; it must be more than "
                                               "0, e.g. 0.0333333 for 30 frames a second")
                                    .arg(quoted(timeAt)));
        double v = 0;
        for (qint64 f = 0; f < qint64(frames); ++f)
            for (size_t j = 0; j < m_channels.size(); ++j)
                for (const QString &channel : m_channels[j])
                    if (!number(
                            [&] {
                                return QStringLiteral("frame %1's %2 of joint '%3'")
                                    .arg(f + 1)
                                    .arg(channel, m_names[j]);
                            },
                            v))
                        return false;
        if (const Token extra = m_tokens.next(); !extra.text.empty() && m_warnings)
            *m_warnings << QStringLiteral("the motion goes on after the %1 frames that Frames: "
                                          "announces (line %2); the rest is left out")
                               .arg(qint64(frames))
                               .arg(extra.line);
        return true;
    }

    static constexpr int kMaxDepth = 256;
    static constexpr int kMaxJoints = 100'000;
    static constexpr double kMaxMagnitude = 1e7;

    Tokens m_tokens;
    const QString &m_path;
    FormatErrors &m_errors;
    QStringList *m_warnings;
    int m_joints = 0;
    std::vector<QString> m_names;
    std::vector<std::vector<QString>> m_channels;
};

} // namespace

bool checkBvh(const QByteArray &data, const QString &path, FormatErrors &errors,
              QStringList *warnings)
{
    return BvhCheck(data, path, errors, warnings).run();
}

} // namespace mpml3d::formats::detail
