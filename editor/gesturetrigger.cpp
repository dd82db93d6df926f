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
    auto *layout = new QVBoxLayout(this);
    layout->setContentsMargins(4, 4, 4, 4);
    auto *form = new QFormLayout;
    m_agent = new QComboBox;
    form->addRow(tr("Agent"), m_agent);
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
    m_buttons = new QGridLayout;
    layout->addLayout(m_buttons);
    auto *stopButton = new QPushButton(tr("Stop (S)"));
    layout->addWidget(stopButton);
    m_adverbs = new QVBoxLayout;
    layout->addLayout(m_adverbs);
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

void GestureTrigger::rebuildGestures()
{
    while (QLayoutItem *item = m_buttons->takeAt(0)) {
        delete item->widget();
        delete item;
    }
    const anim::GestureChannel *channel = m_player ? m_player->body(agent()) : nullptr;
    if (!channel) {
        showAdverbs({});
        return;
    }
    const anim::GestureCatalog &catalog = channel->character().catalog();
    int k = 0;
    for (const anim::GestureDefinition &g : catalog.gestures) {
        const QString name = QString::fromStdString(g.name);
        auto *b = new QPushButton(name);
        b->setToolTip(QString::fromStdString(g.doc));
        connect(b, &QPushButton::clicked, this, [this, name] { trigger(name); });
        m_buttons->addWidget(b, k / 3, k % 3);
        ++k;
    }
    showAdverbs(catalog.gestures.empty() ? QString()
                                         : QString::fromStdString(catalog.gestures.front().name));
}

void GestureTrigger::showAdverbs(const QString &gesture)
{
    while (QLayoutItem *item = m_adverbs->takeAt(0)) {
        if (QLayout *l = item->layout())
            while (QLayoutItem *inner = l->takeAt(0)) {
                delete inner->widget();
                delete inner;
            }
        delete item->widget();
        delete item;
    }
    m_adverbGesture = gesture;
    const anim::GestureChannel *channel = m_player ? m_player->body(agent()) : nullptr;
    if (!channel || gesture.isEmpty()) return;
    const anim::GestureCatalog &catalog = channel->character().catalog();
    const int g = catalog.find(gesture.toStdString());
    if (g < 0) return;
    m_adverbs->addWidget(new QLabel(tr("Adverbs of %1").arg(gesture)));
    for (const anim::AdverbDimension &d : catalog.gestures[size_t(g)].adverbs) {
        const QString name = QString::fromStdString(d.name);
        auto *row = new QHBoxLayout;
        auto *slider = new QSlider(Qt::Horizontal);
        slider->setRange(0, 100);
        const float value = m_adverbValues.value(name, d.defaultValue);
        slider->setValue(int(std::lround((value - d.min) / std::max(1e-6f, d.max - d.min) * 100)));
        auto *label = new QLabel(QStringLiteral("%1 %2").arg(name).arg(value, 0, 'f', 2));
        label->setMinimumWidth(120);
        const float lo = d.min, hi = d.max;
        connect(slider, &QSlider::valueChanged, this, [this, name, label, lo, hi](int v) {
            const float x = lo + (hi - lo) * float(v) / 100.0f;
            label->setText(QStringLiteral("%1 %2").arg(name).arg(x, 0, 'f', 2));
            setAdverb(name, x);
        });
        row->addWidget(label);
        row->addWidget(slider);
        m_adverbs->addLayout(row);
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
    m_triggered = channel->play(r);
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
