#include "inputpanel.h"

#include "mpml/document.h"
#include "player/player.h"
#include "speech/words.h"

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QFormLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QMessageBox>
#include <QPushButton>
#include <QSaveFile>
#include <QScrollArea>
#include <QSlider>
#include <QSpinBox>

namespace mpml3d::editor {

using player::InputValue;

InputPanel::InputPanel(QWidget *parent) : QWidget(parent)
{
    auto *outer = new QVBoxLayout(this);
    outer->setContentsMargins(2, 2, 2, 2);
    auto *bar = new QHBoxLayout;
    auto *save = new QPushButton(tr("Save recording..."));
    auto *replay = new QPushButton(tr("Replay input file..."));
    save->setToolTip(tr("The input given since the start, as an input file"));
    bar->addWidget(save);
    bar->addWidget(replay);
    bar->addStretch();
    outer->addLayout(bar);
    auto *scroll = new QScrollArea;
    scroll->setWidgetResizable(true);
    m_controls = new QWidget;
    m_layout = new QVBoxLayout(m_controls);
    scroll->setWidget(m_controls);
    outer->addWidget(scroll);
    connect(save, &QPushButton::clicked, this, [this] {
        const QString path =
            QFileDialog::getSaveFileName(this, tr("Save input"), QStringLiteral("session.input"));
        if (path.isEmpty()) return;
        QSaveFile f(path);
        const QByteArray bytes = recorded().toUtf8();
        if (!f.open(QIODevice::WriteOnly) || f.write(bytes) != bytes.size() || !f.commit())
            QMessageBox::warning(this, tr("Save input"), f.errorString());
    });
    connect(replay, &QPushButton::clicked, this, [this] {
        const QString path = QFileDialog::getOpenFileName(this, tr("Replay input"));
        if (!path.isEmpty()) Q_EMIT replayRequested(path);
    });
    rebuild();
}

void InputPanel::setPresentation(std::shared_ptr<const Document> document, player::Player *player,
                                 bool newRun)
{
    const bool same = document == m_document;
    m_document = std::move(document);
    m_player = player;
    if (newRun) m_recorded.clear();
    if (!same) rebuild();
    m_controls->setEnabled(player != nullptr);
}

void InputPanel::rebuild()
{
    while (QLayoutItem *item = m_layout->takeAt(0)) {
        delete item->widget();
        delete item;
    }
    if (!m_document) {
        m_layout->addWidget(new QLabel(tr("Play a presentation to give it input.")));
        m_layout->addStretch();
        return;
    }
    const Document &doc = *m_document;
    QStringList entities;
    for (int i : doc.elementsNamed(QStringLiteral("Entity")))
        entities << doc.element(i).attributeValue(QStringLiteral("name"));
    for (int i : doc.elementsNamed(QStringLiteral("Entity"))) {
        const Element &e = doc.element(i);
        if (e.attributeValue(QStringLiteral("type")) != u"user") continue;
        const QString name = e.attributeValue(QStringLiteral("name"));
        auto *box = new QGroupBox(tr("%1 (user)").arg(name));
        auto *form = new QFormLayout(box);
        auto *sentence = new QLineEdit;
        sentence->setPlaceholderText(tr("Type what %1 says, then Enter").arg(name));
        connect(sentence, &QLineEdit::returnPressed, this, [this, name, sentence] {
            say(name, sentence->text());
            sentence->clear();
        });
        form->addRow(tr("Says"), sentence);
        auto *attention = new QSlider(Qt::Horizontal);
        attention->setRange(0, 100);
        attention->setValue(100);
        connect(attention, &QSlider::valueChanged, this, [this, name](int v) {
            set(name, QStringLiteral("attention"),
                {InputValue::Type::Number, v / 100.0, false, {}});
        });
        form->addRow(tr("Attention"), attention);
        auto *emotion = new QComboBox;
        emotion->setEditable(true);
        emotion->addItems({QString(), QStringLiteral("neutral"), QStringLiteral("happy"),
                           QStringLiteral("sad"), QStringLiteral("angry"),
                           QStringLiteral("surprised"), QStringLiteral("bored")});
        connect(emotion, &QComboBox::textActivated, this, [this, name](const QString &t) {
            set(name, QStringLiteral("emotion"), {InputValue::Type::String, 0, false, t});
        });
        form->addRow(tr("Emotion"), emotion);
        auto *gaze = new QComboBox;
        gaze->addItem(QString());
        for (const QString &x : entities)
            if (x != name) gaze->addItem(x);
        connect(gaze, &QComboBox::textActivated, this, [this, name](const QString &t) {
            set(name, QStringLiteral("gazeAt"), {InputValue::Type::String, 0, false, t});
        });
        form->addRow(tr("Looks at"), gaze);
        // The author's own states of the user, by their type.
        for (int c : e.children) {
            const Element &p = doc.element(c);
            if (!p.is(lang::ElementKind::StateParameter)) continue;
            const QString state = p.attributeValue(QStringLiteral("name"));
            const QString type = p.attributeValue(QStringLiteral("type"));
            const QString initial = p.attributeValue(QStringLiteral("value"));
            QWidget *w = nullptr;
            if (type == u"bool") {
                auto *check = new QCheckBox;
                check->setChecked(initial == u"true");
                connect(check, &QCheckBox::toggled, this, [this, name, state](bool on) {
                    set(name, state, {InputValue::Type::Bool, 0, on, {}});
                });
                w = check;
            } else if (type == u"int") {
                auto *spin = new QSpinBox;
                spin->setRange(-1000000, 1000000);
                spin->setValue(initial.toInt());
                connect(spin, &QSpinBox::valueChanged, this, [this, name, state](int v) {
                    set(name, state, {InputValue::Type::Number, double(v), false, {}});
                });
                w = spin;
            } else if (type == u"float") {
                auto *spin = new QDoubleSpinBox;
                spin->setRange(-1e6, 1e6);
                spin->setSingleStep(0.1);
                spin->setValue(initial.toDouble());
                connect(spin, &QDoubleSpinBox::valueChanged, this, [this, name, state](double v) {
                    set(name, state, {InputValue::Type::Number, v, false, {}});
                });
                w = spin;
            } else {
                auto *line = new QLineEdit(initial);
                connect(line, &QLineEdit::returnPressed, this, [this, name, state, line] {
                    set(name, state, {InputValue::Type::String, 0, false, line->text()});
                });
                w = line;
            }
            form->addRow(state, w);
        }
        m_layout->addWidget(box);
    }
    auto *perceptions = new QGroupBox(tr("Perceptions"));
    auto *grid = new QVBoxLayout(perceptions);
    for (int p : doc.elementsNamed(QStringLiteral("Perception"))) {
        const QString name = doc.element(p).attributeValue(QStringLiteral("name"));
        auto *b = new QPushButton(tr("Fire %1").arg(name));
        b->setToolTip(tr("Fires the perception now, as if its trigger had happened"));
        connect(b, &QPushButton::clicked, this, [this, name] { fire(name); });
        grid->addWidget(b);
    }
    m_layout->addWidget(perceptions);
    m_layout->addStretch();
}

void InputPanel::say(const QString &entity, const QString &sentence)
{
    if (!m_player) return;
    double t = m_player->time();
    for (const auto &[b, e] : speech::utteranceWords(sentence)) {
        // saysWord holds the word without the punctuation around it, as the player's own
        // speech sets it.
        qsizetype wb = b, we = e;
        while (wb < we && !sentence[wb].isLetterOrNumber())
            ++wb;
        while (we > wb && !sentence[we - 1].isLetterOrNumber())
            --we;
        player::InputEvent ev;
        ev.time = t;
        ev.entity = entity;
        ev.state = QStringLiteral("saysWord");
        ev.value = {InputValue::Type::String, 0, false, sentence.mid(wb, we - wb)};
        m_player->inject(ev);
        record(t, entity, ev.state, ev.value.toString());
        t += kWordGap;
    }
}

void InputPanel::set(const QString &entity, const QString &state, const InputValue &value)
{
    if (!m_player) return;
    player::InputEvent ev;
    ev.time = m_player->time();
    ev.entity = entity;
    ev.state = state;
    ev.value = value;
    m_player->inject(ev);
    record(ev.time, entity, state, value.toString());
}

bool InputPanel::fire(const QString &perception)
{
    return m_player && m_player->fire(perception);
}

void InputPanel::note(const QString &entity, const QString &state, const QString &valueText)
{
    if (m_player) record(m_player->time(), entity, state, valueText);
}

void InputPanel::record(double time, const QString &entity, const QString &state,
                        const QString &value)
{
    m_recorded << QStringLiteral("%1 %2.%3 %4").arg(time, 0, 'f', 3).arg(entity, state, value);
}

QString InputPanel::recorded() const
{
    QStringList lines = m_recorded;
    std::stable_sort(lines.begin(), lines.end(), [](const QString &a, const QString &b) {
        return a.section(u' ', 0, 0).toDouble() < b.section(u' ', 0, 0).toDouble();
    });
    return lines.isEmpty() ? QString() : lines.join(u'\n') + u'\n';
}

} // namespace mpml3d::editor
