// The catalog pane's side of the running presentation, the phase editor and the preview:
// the bindings that drive the gesture shown, the probe that follows the engine's adverbs,
// the typed times and flags of a phase, the preview's controls.
#include "editor/adverbs/catalogpane.h"

#include "documents/catalogdocument.h"
#include "editor/adverbs/adverbplot.h"
#include "editor/adverbs/gesturepreview.h"
#include "editor/adverbs/phasetimeline.h"
#include "mpml/resources.h"
#include "player/playback.h"
#include "workspace/workspace.h"

#include <QCheckBox>
#include <QDoubleSpinBox>
#include <QFileInfo>
#include <QLabel>
#include <QSlider>
#include <QTableWidget>
#include <QToolButton>

#include <algorithm>
#include <cmath>

namespace mpml3d::editor {

namespace {
QString number(double v)
{
    return QString::number(v, 'g', 4);
}
} // namespace

void CatalogPane::fillBindings()
{
    std::vector<GestureBinding> found;
    const int g = gesture();
    if (m_workspace && m_catalog && g >= 0) {
        const anim::GestureDefinition &def = m_catalog->catalog().gestures[size_t(g)];
        std::vector<std::shared_ptr<const Validation>> checks;
        for (studio::Document *d : m_workspace->documents())
            if (auto *script = qobject_cast<studio::ScriptDocument *>(d);
                script && !script->isCatalog() && script->lastCheck())
                checks.push_back(script->lastCheck());
        // The run's script as it was checked for the run (its text may have changed since).
        if (const auto playing = m_workspace->playingCheck()) checks.push_back(playing);
        for (const auto &check : checks) {
            if (!check->result.document) continue;
            for (GestureBinding &b : bindingsOf(*check->result.document, *m_workspace->resources(),
                                                m_catalog->fileName(), def))
                if (std::find(found.begin(), found.end(), b) == found.end())
                    found.push_back(std::move(b));
        }
    }
    if (found == m_bindingList && m_bindings->rowCount() == int(found.size())) return;
    m_bindingList = std::move(found);
    m_bindings->clear();
    m_bindings->setColumnCount(4);
    m_bindings->setHorizontalHeaderLabels(
        {tr("Agent"), tr("State parameter"), tr("Adverb"), tr("Where")});
    m_bindings->setRowCount(int(m_bindingList.size()));
    for (int r = 0; r < int(m_bindingList.size()); ++r) {
        const GestureBinding &b = m_bindingList[size_t(r)];
        m_bindings->setItem(r, 0, new QTableWidgetItem(b.entity));
        m_bindings->setItem(r, 1, new QTableWidgetItem(b.parameter));
        m_bindings->setItem(r, 2, new QTableWidgetItem(b.adverb));
        auto *where = new QTableWidgetItem(
            QStringLiteral("%1:%2")
                .arg(b.script.isEmpty() ? tr("untitled") : QFileInfo(b.script).fileName())
                .arg(b.line));
        where->setToolTip(b.script);
        m_bindings->setItem(r, 3, where);
    }
    m_bindings->resizeColumnsToContents();
}

void CatalogPane::followLive()
{
    if (!m_live) return;
    const int g = gesture();
    const QString name =
        g >= 0 ? QString::fromStdString(m_catalog->catalog().gestures[size_t(g)].name) : QString();
    m_live->follow(m_workspace->selection().entity, name);
    showLive();
}

void CatalogPane::showLive()
{
    if (!m_live) return;
    const bool playing = m_workspace->playback()->loaded() && gesture() >= 0;
    const AdverbSpace &space = m_plot->space();
    if (m_live->live() && int(m_live->values().size()) == space.dimensions()) {
        m_plot->setProbe(m_live->values());
        QStringList values;
        for (int d = 0; d < space.dimensions(); ++d) {
            QString text =
                QStringLiteral("%1 %2").arg(QString::fromStdString(space.adverbs()[size_t(d)].name),
                                            number(double(m_live->values()[size_t(d)])));
            for (const GestureBinding &b : m_bindingList)
                if (b.adverbIndex == d && b.entity == m_live->entity())
                    text += tr(" (from %1)").arg(b.parameter);
            values << text;
        }
        m_liveLabel->setText(
            tr("Live: %1 performs %2 with %3; the probe follows.")
                .arg(m_live->entity(), m_live->gestureName(), values.join(QStringLiteral(", "))));
    } else if (playing) {
        m_liveLabel->setText(
            m_live->entity().isEmpty()
                ? tr("Playing: the probe follows the first agent that performs %1.")
                      .arg(m_live->gestureName())
                : tr("Playing: %1 does not perform %2 now.")
                      .arg(m_live->entity(), m_live->gestureName()));
    }
    m_liveLabel->setVisible(playing);
}

void CatalogPane::fillPhaseEditor()
{
    const int s = m_timeline->selectedSample(), k = m_timeline->selectedPhase();
    const bool on = m_catalog && s >= 0 && k >= 0 && m_catalog->isValid();
    for (QWidget *w : std::initializer_list<QWidget *>{m_phaseBegin, m_phaseEnd, m_performing,
                                                       m_vital, m_vitalHold})
        w->setEnabled(on);
    if (!on) {
        m_phaseLabel->setText(tr("Click a phase to type its times and flags"));
        return;
    }
    const anim::Phase &p = m_timeline->phases(s)[size_t(k)];
    m_phaseLabel->setText(tr("%1 of %2:")
                              .arg(QString::fromStdString(p.name),
                                   QFileInfo(QString::fromStdString(m_catalog->catalog()
                                                                        .gestures[size_t(gesture())]
                                                                        .samples[size_t(s)]
                                                                        .animation))
                                       .fileName()));
    const QSignalBlocker b1(m_phaseBegin), b2(m_phaseEnd);
    m_phaseBegin->setValue(double(p.begin));
    m_phaseEnd->setValue(double(p.end));
    m_performing->setChecked(p.performing);
    m_vital->setChecked(p.vital);
    m_vitalHold->setChecked(p.vitalHold);
}

void CatalogPane::phaseTimeTyped(bool end)
{
    const int s = m_timeline->selectedSample(), k = m_timeline->selectedPhase();
    if (!m_catalog || s < 0 || k < 0) return;
    const float value = float((end ? m_phaseEnd : m_phaseBegin)->value());
    if (!m_timeline->moveBoundary(s, k, end, value)) say(m_timeline->refusal(), false);
    fillPhaseEditor(); // what the file says now, moved or not
}

void CatalogPane::phaseFlagsTyped()
{
    const int s = m_timeline->selectedSample(), k = m_timeline->selectedPhase();
    if (!m_catalog || s < 0 || k < 0 || gesture() < 0) return;
    const QString animation = QString::fromStdString(
        m_catalog->catalog().gestures[size_t(gesture())].samples[size_t(s)].animation);
    if (!m_catalog->setPhaseFlags(animation, k, m_performing->isChecked(), m_vital->isChecked(),
                                  m_vitalHold->isChecked()))
        say(m_catalog->refusal(), false);
    fillPhaseEditor();
}

bool CatalogPane::startPreview()
{
    m_preview->setProbe(m_plot->probe());
    m_preview->setGesture(gesture());
    m_preview->setLooping(m_loop->isChecked());
    if (!m_preview->start()) {
        m_previewButton->setChecked(false);
        return say(tr("No preview: %1").arg(m_preview->error()), false);
    }
    return say(
        tr("Previewing %1 of %2 in the viewport; the probe sets its adverbs.")
            .arg(QString::fromStdString(m_catalog->catalog().gestures[size_t(gesture())].name),
                 QFileInfo(m_catalog->fileName()).fileName()),
        true);
}

void CatalogPane::showPreviewTime()
{
    const bool on = m_preview->active();
    m_scrub->setEnabled(on);
    m_previewTime->setText(on ? QStringLiteral("%1 / %2 s")
                                    .arg(m_preview->time(), 0, 'f', 2)
                                    .arg(m_preview->duration(), 0, 'f', 2)
                              : QString());
    const double d = m_preview->duration();
    const QSignalBlocker block(m_scrub); // a time shown, not one chosen
    m_scrub->setValue(on && d > 0 ? int(std::lround(1000.0 * m_preview->time() / d)) : 0);
}

} // namespace mpml3d::editor
