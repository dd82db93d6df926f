#include "trace.h"

#include <QIODevice>

#include <cmath>

namespace mpml3d::player {

QString jsonString(const QString &s)
{
    QString out;
    out.reserve(s.size() + 2);
    out += u'"';
    for (QChar c : s) {
        switch (c.unicode()) {
        case u'"':
            out += QStringLiteral("\\\"");
            break;
        case u'\\':
            out += QStringLiteral("\\\\");
            break;
        case u'\n':
            out += QStringLiteral("\\n");
            break;
        case u'\r':
            out += QStringLiteral("\\r");
            break;
        case u'\t':
            out += QStringLiteral("\\t");
            break;
        default:
            if (c.unicode() < 0x20)
                out += QStringLiteral("\\u%1").arg(c.unicode(), 4, 16, QLatin1Char('0'));
            else
                out += c;
        }
    }
    out += u'"';
    return out;
}

static QString jsonNumber(double v)
{
    if (!std::isfinite(v)) return QStringLiteral("null");
    if (v == std::floor(v) && std::fabs(v) < 1e15) return QString::number(qint64(v));
    return QString::number(v, 'g', 10);
}

TraceEvent &TraceEvent::field(const QString &key, const QString &jsonValue)
{
    fields.append({key, jsonValue});
    return *this;
}

TraceEvent &TraceEvent::text(const QString &key, const QString &value)
{
    return field(key, jsonString(value));
}

TraceEvent &TraceEvent::number(const QString &key, double value)
{
    return field(key, jsonNumber(value));
}

QString TraceEvent::toJsonLine() const
{
    QString line = QStringLiteral("{\"t\":%1,\"ev\":%2").arg(time, 0, 'f', 3).arg(jsonString(kind));
    for (const auto &[key, value] : fields)
        line += QStringLiteral(",%1:%2").arg(jsonString(key), value);
    line += u'}';
    return line;
}

void TraceWriter::event(const TraceEvent &e)
{
    if (m_failed) return;
    m_buffer += e.toJsonLine().toUtf8();
    m_buffer += '\n';
    if (m_buffer.size() >= 64 * 1024) flush();
}

bool TraceWriter::flush()
{
    if (m_failed) return false;
    if (!m_buffer.isEmpty()) {
        m_failed = m_device->write(m_buffer) != m_buffer.size();
        m_buffer.resize(0); // keeps its capacity for the next lines
    }
    return !m_failed;
}

QString TraceWriter::error() const
{
    return m_device->errorString();
}

} // namespace mpml3d::player
