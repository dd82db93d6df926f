#include "statevalue.h"

#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonValue>

namespace mpml3d {

StateValue StateValue::parse(lang::StateType t, QStringView text)
{
    const QStringView v = text.trimmed();
    switch (t) {
    case lang::StateType::Float:
    case lang::StateType::Int:
        return fromNumber(v.toDouble(), t);
    case lang::StateType::Bool:
        return fromBool(v == u"true" || v == u"1");
    case lang::StateType::String:
        return fromText(text.toString());
    }
    return {};
}

QString StateValue::toJson() const
{
    switch (type) {
    case lang::StateType::Float:
        return QString::number(number, 'g', 12);
    case lang::StateType::Int:
        return QString::number(qint64(number));
    case lang::StateType::Bool:
        return boolean ? QStringLiteral("true") : QStringLiteral("false");
    case lang::StateType::String: {
        // A JSON string literal with the escapes JSON needs.
        const QByteArray quoted = QJsonDocument(QJsonArray{text}).toJson(QJsonDocument::Compact);
        return QString::fromUtf8(quoted.sliced(1, quoted.size() - 2));
    }
    }
    return {};
}

} // namespace mpml3d
