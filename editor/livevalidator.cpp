#include "livevalidator.h"

#include "mpml/resources.h"

#include <QCoreApplication>
#include <QThreadPool>

namespace mpml3d::editor {

namespace {

void addCommandTokens(const Document &doc, const script::Command &c,
                      std::vector<std::pair<script::Span, TokenKind>> &out)
{
    out.emplace_back(c.entitySpan, TokenKind::Entity);
    out.emplace_back(c.nameSpan, TokenKind::Command);
    for (const script::Argument &a : c.args) {
        if (!a.name.isEmpty()) out.emplace_back(a.nameSpan, TokenKind::Keyword);
        switch (a.value.kind) {
        case script::Value::Kind::String:
            out.emplace_back(a.value.span, TokenKind::String);
            break;
        case script::Value::Kind::Number:
            out.emplace_back(a.value.span, TokenKind::Number);
            break;
        case script::Value::Kind::Bool:
            out.emplace_back(a.value.span, TokenKind::Keyword);
            break;
        case script::Value::Kind::Identifier:
            out.emplace_back(a.value.span, TokenKind::Entity);
            break;
        case script::Value::Kind::None:
            break;
        }
    }
    Q_UNUSED(doc);
}

} // namespace

LiveValidator::LiveValidator(QObject *parent)
    : QObject(parent), m_resources(std::make_shared<ResourceLocator>()),
      m_alive(std::make_shared<bool>(true))
{
    m_timer.setSingleShot(true);
    m_timer.setInterval(250);
    connect(&m_timer, &QTimer::timeout, this, &LiveValidator::start);
}

LiveValidator::~LiveValidator()
{
    *m_alive = false; // a worker still running drops its result
}

void LiveValidator::schedule(const QString &text)
{
    m_pending = text;
    ++m_generation;
    m_timer.start();
}

void LiveValidator::checkNow(const QString &text)
{
    m_pending = text;
    ++m_generation;
    m_timer.stop();
    start();
}

void LiveValidator::start()
{
    const quint64 generation = m_generation;
    const QString text = m_pending, fileName = m_fileName;
    auto resources = m_resources;
    auto alive = m_alive;
    ++m_running;
    QThreadPool::globalInstance()->start([this, generation, text, fileName, resources, alive] {
        auto v =
            std::make_shared<const Validation>(run(generation, text, fileName, resources.get()));
        // Delivered through the application object, which outlives the validator: `alive`
        // tells on the GUI thread whether the validator still exists.
        QMetaObject::invokeMethod(
            QCoreApplication::instance(),
            [this, v, alive] {
                if (!*alive) return;
                --m_running;
                if (v->generation == m_generation) Q_EMIT finished(v);
            },
            Qt::QueuedConnection);
    });
}

Validation LiveValidator::run(quint64 generation, const QString &text, const QString &fileName,
                              const ResourceLocator *resources)
{
    Validation v;
    v.generation = generation;
    v.text = text;
    v.result = checkText(text, fileName, resources);
    const Document &doc = *v.result.document;
    std::vector<std::pair<script::Span, TokenKind>> spans;
    for (const Element &e : doc.elements) {
        if (e.command) addCommandTokens(doc, *e.command, spans);
        for (const Attribute &a : e.attributes)
            if (a.eventRefs)
                for (const script::EventRef &r : *a.eventRefs)
                    spans.emplace_back(r.span, TokenKind::Reference);
    }
    v.tokens.reserve(spans.size());
    for (const auto &[span, kind] : spans)
        if (span.end > span.begin)
            v.tokens.push_back({doc.sourceMap().pos(span.begin).offset,
                                doc.sourceMap().pos(span.end).offset, kind});
    return v;
}

} // namespace mpml3d::editor
