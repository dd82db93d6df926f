#include "gesturetrigger.h"

#include "anim/catalog.h"
#include "anim/character.h"
#include "player/playback.h"
#include "player/player.h"

#include <QCheckBox>
#include <QComboBox>
#include <QFormLayout>
#include <QGridLayout>
#include <QLabel>
#include <QPushButton>
#include <QScrollArea>
#include <QShortcut>
#include <QSlider>
#include <QVBoxLayout>

namespace mpml3d::editor {

namespace {

constexpr anim::TransitionVariant kVariants[] = {anim::TransitionVariant::C0,
                                                 anim::TransitionVariant::C1,
                                                 anim::TransitionVariant::C1A,
                                                 anim::TransitionVariant::C1AL,
                                                 anim::TransitionVariant::C1ALS,
                                                 anim::TransitionVariant::LinearFade,
                                                 anim::TransitionVariant::Inertialization};

} // namespace

GestureTrigger::GestureTrigger(player::Playback *playback, QWidget *parent)
    : QWidget(parent), m_playback(playback)
{
    // The controls scroll: the dock's minimum size is not theirs, so a run that fills in
    // the buttons does not resize the docks around it.
    auto *scroll = new QScrollArea;
    scroll->setWidgetResizable(true);
    scroll->setFrameShape(QFrame::NoFrame);
    auto *content = new QWidget;
    scroll->setWidget(content);
    auto *outer = new QVBoxLayout(this);
    outer->setContentsMargins(0, 0, 0, 0);
    outer->addWidget(scroll);
    auto *layout = new QVBoxLayout(content);
    layout->setContentsMargins(4, 4, 4, 4);
    // What is clicked most comes first (the agent, its gestures, Stop, the adverbs), so it
    // is in sight in a low dock; the settings follow.
    auto *top = new QFormLayout;
    m_agent = new QComboBox;
    top->addRow(tr("Agent"), m_agent);
    layout->addLayout(top);
    m_buttons = new QGridLayout;
    layout->addLayout(m_buttons);
    auto *stopButton = new QPushButton(tr("Stop (S)"));
    layout->addWidget(stopButton);
    m_adverbs = new QVBoxLayout;
    // Labels keep a text while hidden: an empty label is lower, and the room kept would
    // change when the text comes.
    m_adverbTitle = new QLabel(tr("Adverbs"));
    QSizePolicy keep = m_adverbTitle->sizePolicy();
    keep.setRetainSizeWhenHidden(true);
    m_adverbTitle->setSizePolicy(keep);
    m_adverbs->addWidget(m_adverbTitle);
    layout->addLayout(m_adverbs);
    auto *form = new QFormLayout;
    m_variant = new QComboBox;
    for (anim::TransitionVariant v : kVariants)
        m_variant->addItem(QString::fromUtf8(anim::variantName(v)), int(v));
    m_variant->setCurrentIndex(3); // C1AL, the engine's default
    form->addRow(tr("Transition"), m_variant);
    m_scale = new QSlider(Qt::Horizontal);
    m_scale->setRange(25, 400); // percent
    m_scale->setValue(100);
    m_scaleLabel = new QLabel(QStringLiteral("1.00\u00d7"));
    auto *scaleRow = new QHBoxLayout;
    scaleRow->addWidget(m_scale);
    scaleRow->addWidget(m_scaleLabel);
    form->addRow(tr("Duration scale"), scaleRow);
    layout->addLayout(form);
    auto *checks = new QGridLayout;
    m_interrupt = new QCheckBox(tr("Anytime interruption"));
    m_interrupt->setChecked(true);
    m_repeat = new QCheckBox(tr("Repeat"));
    m_slow = new QCheckBox(tr("Slow motion"));
    m_secondary = new QCheckBox(tr("Secondary motion"));
    m_secondary->setChecked(true);
    checks->addWidget(m_interrupt, 0, 0);
    checks->addWidget(m_repeat, 0, 1);
    checks->addWidget(m_slow, 1, 0);
    checks->addWidget(m_secondary, 1, 1);
    layout->addLayout(checks);
    layout->addStretch();

    connect(m_agent, &QComboBox::currentTextChanged, this, [this] { rebuildGestures(); });
    connect(m_variant, &QComboBox::currentIndexChanged, this, &GestureTrigger::applySettings);
    connect(m_scale, &QSlider::valueChanged, this, [this](int v) {
        m_scaleLabel->setText(QStringLiteral("%1\u00d7").arg(v / 100.0, 0, 'f', 2));
        applySettings();
    });
    connect(m_secondary, &QCheckBox::toggled, this, &GestureTrigger::applySettings);
    connect(m_slow, &QCheckBox::toggled, this,
            [this](bool on) { m_playback->setSpeed(on ? 0.1 : 1.0); });
    connect(stopButton, &QPushButton::clicked, this, &GestureTrigger::stop);
    auto *s = new QShortcut(QKeySequence(Qt::Key_S), this);
    s->setContext(Qt::WidgetWithChildrenShortcut);
    connect(s, &QShortcut::activated, this, &GestureTrigger::stop);
    setPlayer(nullptr);
}

void GestureTrigger::setPlayer(player::Player *player)
{
    m_player = player;
    m_triggered = 0;
    const QString previous = m_agent->currentText();
    m_agent->blockSignals(true);
    m_agent->clear();
    if (player) m_agent->addItems(player->bodies());
    const int k = m_agent->findText(previous);
    if (k >= 0) m_agent->setCurrentIndex(k);
    m_agent->blockSignals(false);
    setEnabled(player && m_agent->count() > 0);
    rebuildGestures();
    applySettings();
}

void GestureTrigger::selectAgent(const QString &agent)
{
    const int k = m_agent->findText(agent);
    if (k >= 0) m_agent->setCurrentIndex(k);
}

QString GestureTrigger::agent() const
{
    return m_agent->currentText();
}

QStringList GestureTrigger::gestureButtons() const
{
    QStringList out;
    for (int i = 0; i < m_buttons->count(); ++i)
        if (auto *b = qobject_cast<QPushButton *>(m_buttons->itemAt(i)->widget())) out << b->text();
    return out;
}

QStringList GestureTrigger::adverbRows() const
{
    QStringList out;
    for (const AdverbRow &row : m_rows)
        if (!row.name.isEmpty()) out << row.name;
    return out;
}

void GestureTrigger::rebuildGestures()
{
    while (QLayoutItem *item = m_buttons->takeAt(0)) {
        delete item->widget();
        delete item;
    }
    for (const AdverbRow &row : m_rows) {
        delete row.label;
        delete row.slider;
    }
    m_rows.clear();
    while (QLayoutItem *item = m_adverbs->takeAt(1)) // the title stays
        delete item;
    const anim::GestureChannel *channel = m_player ? m_player->body(agent()) : nullptr;
    if (!channel) {
        showAdverbs({});
        return;
    }
    const anim::GestureCatalog &catalog = channel->character().catalog();
    int k = 0;
    size_t mostAdverbs = 0;
    for (const anim::GestureDefinition &g : catalog.gestures) {
        const QString name = QString::fromStdString(g.name);
        auto *b = new QPushButton(name);
        b->setToolTip(QString::fromStdString(g.doc));
        connect(b, &QPushButton::clicked, this, [this, name] { trigger(name); });
        m_buttons->addWidget(b, k / 3, k % 3);
        ++k;
        mostAdverbs = std::max(mostAdverbs, g.adverbs.size());
    }
    // A row for each adverb the richest gesture has: a hidden row keeps its room.
    for (size_t r = 0; r < mostAdverbs; ++r) {
        AdverbRow row;
        row.label = new QLabel(QStringLiteral("0.00"));
        row.label->setMinimumWidth(120);
        row.slider = new QSlider(Qt::Horizontal);
        row.slider->setRange(0, 100);
        for (QWidget *w : {static_cast<QWidget *>(row.label), static_cast<QWidget *>(row.slider)}) {
            QSizePolicy p = w->sizePolicy();
            p.setRetainSizeWhenHidden(true);
            w->setSizePolicy(p);
        }
        auto *line = new QHBoxLayout;
        line->addWidget(row.label);
        line->addWidget(row.slider);
        m_adverbs->addLayout(line);
        connect(row.slider, &QSlider::valueChanged, this, [this, r](int v) {
            const AdverbRow &at = m_rows[r];
            if (at.name.isEmpty()) return;
            const float x = at.lo + (at.hi - at.lo) * float(v) / 100.0f;
            at.label->setText(QStringLiteral("%1 %2").arg(at.name).arg(x, 0, 'f', 2));
            setAdverb(at.name, x);
        });
        m_rows.push_back(row);
    }
    showAdverbs(catalog.gestures.empty() ? QString()
                                         : QString::fromStdString(catalog.gestures.front().name));
}

void GestureTrigger::showAdverbs(const QString &gesture)
{
    m_adverbGesture = gesture;
    const anim::GestureChannel *channel = m_player ? m_player->body(agent()) : nullptr;
    const anim::GestureCatalog *catalog = channel ? &channel->character().catalog() : nullptr;
    const int g = catalog && !gesture.isEmpty() ? catalog->find(gesture.toStdString()) : -1;
    const std::vector<anim::AdverbDimension> none;
    const auto &adverbs = g >= 0 ? catalog->gestures[size_t(g)].adverbs : none;
    if (g >= 0) m_adverbTitle->setText(tr("Adverbs of %1").arg(gesture));
    m_adverbTitle->setVisible(g >= 0);
    for (size_t r = 0; r < m_rows.size(); ++r) {
        AdverbRow &row = m_rows[r];
        const bool shown = r < adverbs.size();
        row.name = shown ? QString::fromStdString(adverbs[r].name) : QString();
        row.label->setVisible(shown);
        row.slider->setVisible(shown);
        if (!shown) continue;
        const anim::AdverbDimension &d = adverbs[r];
        row.lo = d.min;
        row.hi = d.max;
        const float value = m_adverbValues.value(row.name, d.defaultValue);
        const QSignalBlocker quiet(row.slider);
        row.slider->setValue(
            int(std::lround((value - d.min) / std::max(1e-6f, d.max - d.min) * 100)));
        row.label->setText(QStringLiteral("%1 %2").arg(row.name).arg(value, 0, 'f', 2));
    }
}

bool GestureTrigger::trigger(const QString &gesture)
{
    anim::GestureChannel *channel = m_player ? m_player->body(agent()) : nullptr;
    if (!channel) return false;
    const anim::Character &ch = channel->character();
    const int g = ch.findGesture(gesture.toStdString());
    if (g < 0) return false;
    anim::GestureRequest r;
    r.gesture = g;
    for (const anim::AdverbDimension &d : ch.catalog().gestures[size_t(g)].adverbs)
        r.adverbs.push_back(m_adverbValues.value(QString::fromStdString(d.name), d.defaultValue));
    r.interrupt = m_interrupt->isChecked();
    r.repeat = m_repeat->isChecked();
    r.variant = kVariants[m_variant->currentIndex()];
    if (gesture != m_adverbGesture) showAdverbs(gesture);
    const bool ended = m_player->finished();
    m_triggered = m_player->playGesture(agent(), r);
    if (ended) {
        // The presentation is over and the clock stood still: it runs on for the gesture.
        m_playback->play();
        Q_EMIT message(tr("The presentation has ended: %1 plays on %2 alone (Ctrl+F5 plays the "
                          "presentation again).")
                           .arg(gesture, agent()));
    } else if (!m_playback->running()) {
        Q_EMIT message(tr("Paused: %1 starts when the presentation goes on (F5).").arg(gesture));
    }
    return true;
}

void GestureTrigger::stop()
{
    if (anim::GestureChannel *channel = m_player ? m_player->body(agent()) : nullptr)
        channel->stop();
}

void GestureTrigger::setInterrupt(bool on)
{
    m_interrupt->setChecked(on);
}

void GestureTrigger::setRepeat(bool on)
{
    m_repeat->setChecked(on);
}

void GestureTrigger::setAdverb(const QString &name, float value)
{
    m_adverbValues.insert(name, value);
    // The gesture playing follows the slider at once (its adverbs change while it runs).
    anim::GestureChannel *channel = m_player ? m_player->body(agent()) : nullptr;
    if (!channel || !m_triggered) return;
    const anim::Character &ch = channel->character();
    const int g = ch.findGesture(m_adverbGesture.toStdString());
    if (g < 0) return;
    const auto &adverbs = ch.catalog().gestures[size_t(g)].adverbs;
    for (size_t d = 0; d < adverbs.size(); ++d)
        if (QString::fromStdString(adverbs[d].name) == name)
            channel->setAdverb(m_triggered, int(d), value); // false once it has ended
}

void GestureTrigger::applySettings()
{
    if (!m_player) return;
    for (const QString &body : m_player->bodies()) {
        anim::GestureChannel *channel = m_player->body(body);
        anim::TransitionSettings s = channel->settings();
        s.variant = kVariants[std::max(0, m_variant->currentIndex())];
        s.durationScale = float(m_scale->value()) / 100.0f;
        channel->setSettings(s);
        channel->setSecondaryEnabled(m_secondary->isChecked());
    }
}

} // namespace mpml3d::editor
