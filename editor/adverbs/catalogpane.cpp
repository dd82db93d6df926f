#include "editor/adverbs/catalogpane.h"

#include "anim/verb.h"
#include "documents/catalogdocument.h"
#include "editor/adverbs/adverbplot.h"
#include "editor/adverbs/gesturepreview.h"
#include "editor/adverbs/phasetimeline.h"
#include "editor/adverbs/weightbars.h"
#include "formats/importer.h"
#include "mpml/resources.h"
#include "player/playback.h"
#include "workspace/workspace.h"

#include <QCheckBox>
#include <QComboBox>
#include <QDir>
#include <QDoubleSpinBox>
#include <QFile>
#include <QFileDialog>
#include <QFileInfo>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QListWidget>
#include <QPushButton>
#include <QScrollArea>
#include <QSlider>
#include <QSplitter>
#include <QTabWidget>
#include <QTableWidget>
#include <QToolButton>
#include <QVBoxLayout>

#include <algorithm>
#include <cmath>

namespace mpml3d::editor {

namespace {
QString number(double v)
{
    return QString::number(v, 'g', 4);
}

QIcon swatch(int sample)
{
    QPixmap pixmap(12, 12);
    const auto colours = sampleColours();
    pixmap.fill(QColor::fromRgb(colours[size_t(sample) % colours.size()]));
    return QIcon(pixmap);
}

QTableWidget *table(QWidget *parent)
{
    auto *t = new QTableWidget(parent);
    t->setSelectionBehavior(QAbstractItemView::SelectRows);
    t->setSelectionMode(QAbstractItemView::SingleSelection);
    t->verticalHeader()->hide();
    t->horizontalHeader()->setStretchLastSection(true);
    t->setWordWrap(false);
    return t;
}

/// A phase's boundaries in order: what the engine aligns across samples (eq. 5.2).
std::vector<float> boundaries(const std::vector<anim::Phase> &phases)
{
    std::vector<float> out;
    for (const anim::Phase &p : phases) {
        out.push_back(p.begin);
        out.push_back(p.end);
    }
    return out;
}
} // namespace

CatalogPane::CatalogPane(studio::Workspace *workspace, QWidget *parent)
    : QWidget(parent), m_workspace(workspace)
{
    auto *column = new QVBoxLayout(this);
    column->setContentsMargins(4, 4, 4, 4);
    m_banner = new QLabel;
    m_banner->setWordWrap(true);
    m_banner->setTextInteractionFlags(Qt::TextSelectableByMouse);
    m_banner->hide();
    column->addWidget(m_banner);
    auto *split = new QSplitter(Qt::Horizontal);
    column->addWidget(split, 1);
    m_gestures = new QListWidget;
    m_gestures->setMinimumWidth(90);
    split->addWidget(m_gestures);

    auto *right = new QWidget;
    auto *rc = new QVBoxLayout(right);
    rc->setContentsMargins(0, 0, 0, 0);
    auto *axes = new QHBoxLayout;
    m_xAxis = new QComboBox;
    m_yAxis = new QComboBox;
    m_snap = new QCheckBox(tr("Snap to grid"));
    axes->addWidget(new QLabel(tr("Horizontal:")));
    axes->addWidget(m_xAxis, 1);
    axes->addWidget(new QLabel(tr("Vertical:")));
    axes->addWidget(m_yAxis, 1);
    axes->addWidget(m_snap);
    rc->addLayout(axes);
    // The preview in the viewport: play, loop or hold at a time.
    m_preview = new GesturePreview(workspace ? workspace->resourceCache() : nullptr, this);
    auto *previewRow = new QHBoxLayout;
    m_previewButton = new QToolButton;
    m_previewButton->setText(tr("Preview"));
    m_previewButton->setCheckable(true);
    m_previewButton->setToolTip(tr("Plays the gesture on its character in the viewport, "
                                   "blended for the probe (F5)"));
    m_loop = new QCheckBox(tr("Loop"));
    m_loop->setChecked(true);
    m_scrub = new QSlider(Qt::Horizontal);
    m_scrub->setRange(0, 1000);
    m_scrub->setToolTip(tr("Holds the preview at a time of the blended gesture"));
    m_previewTime = new QLabel;
    m_previewTime->setMinimumWidth(
        fontMetrics().horizontalAdvance(QStringLiteral("0.000 / 0.000 s")));
    previewRow->addWidget(m_previewButton);
    previewRow->addWidget(m_loop);
    previewRow->addWidget(m_scrub, 1);
    previewRow->addWidget(m_previewTime);
    rc->addLayout(previewRow);
    m_pinBox = new QWidget;
    m_pins = new QFormLayout(m_pinBox);
    m_pins->setContentsMargins(0, 0, 0, 0);
    rc->addWidget(m_pinBox);
    auto *vsplit = new QSplitter(Qt::Vertical);
    rc->addWidget(vsplit, 1);
    m_plot = new AdverbPlot;
    vsplit->addWidget(m_plot);
    auto *lower = new QWidget;
    auto *lc = new QVBoxLayout(lower);
    lc->setContentsMargins(0, 0, 0, 0);
    m_probeLabel = new QLabel;
    lc->addWidget(m_probeLabel);
    m_liveLabel = new QLabel;
    m_liveLabel->setWordWrap(true);
    m_liveLabel->hide();
    lc->addWidget(m_liveLabel);
    m_bars = new WeightBars;
    lc->addWidget(m_bars);
    auto *tabs = new QTabWidget;
    auto *samplesPage = new QWidget;
    auto *sc = new QVBoxLayout(samplesPage);
    sc->setContentsMargins(0, 0, 0, 0);
    m_samples = table(samplesPage);
    sc->addWidget(m_samples);
    auto *buttons = new QHBoxLayout;
    m_add = new QPushButton(tr("Add sample..."));
    m_add->setToolTip(tr("Adds a sample at the probe from an animation file (.anim.xml, or "
                         "any file mpml3d import reads, imported on the way)"));
    m_duplicate = new QPushButton(tr("Duplicate"));
    m_remove = new QPushButton(tr("Remove"));
    buttons->addWidget(m_add);
    buttons->addWidget(m_duplicate);
    buttons->addWidget(m_remove);
    buttons->addStretch();
    sc->addLayout(buttons);
    tabs->addTab(samplesPage, tr("Samples"));
    auto *phasesPage = new QWidget;
    auto *pc = new QVBoxLayout(phasesPage);
    pc->setContentsMargins(0, 0, 0, 0);
    m_timeline = new PhaseTimeline;
    m_timeline->setToolTip(tr("The samples' phases on one time axis; dotted lines join the "
                              "keytimes the engine aligns (eq. 5.2). Drag a boundary to move "
                              "it; click a phase to type its times and flags."));
    pc->addWidget(m_timeline);
    auto *phaseRow = new QHBoxLayout;
    m_phaseLabel = new QLabel(tr("Click a phase"));
    m_phaseBegin = new QDoubleSpinBox;
    m_phaseEnd = new QDoubleSpinBox;
    for (QDoubleSpinBox *box : {m_phaseBegin, m_phaseEnd}) {
        box->setDecimals(3);
        box->setRange(0, 3600);
        box->setSingleStep(0.01);
        box->setSuffix(tr(" s"));
        box->setKeyboardTracking(false);
    }
    m_performing = new QCheckBox(tr("performing"));
    m_vital = new QCheckBox(tr("vital"));
    m_vitalHold = new QCheckBox(tr("vital hold"));
    m_vital->setToolTip(tr("A transition waits until the next phase that is not vital"));
    m_vitalHold->setToolTip(tr("A vital hold: vital, but skipped once the gesture is interrupted"));
    phaseRow->addWidget(m_phaseLabel, 1);
    phaseRow->addWidget(m_phaseBegin);
    phaseRow->addWidget(new QLabel(QStringLiteral("\u2013")));
    phaseRow->addWidget(m_phaseEnd);
    phaseRow->addWidget(m_performing);
    phaseRow->addWidget(m_vital);
    phaseRow->addWidget(m_vitalHold);
    pc->addLayout(phaseRow);
    m_phases = table(phasesPage);
    m_phases->setEditTriggers(QAbstractItemView::NoEditTriggers);
    pc->addWidget(m_phases, 1);
    // In a scroll area: the timeline, its editor row and the table never widen or lengthen
    // the pane.
    auto *phasesScroll = new QScrollArea;
    phasesScroll->setWidget(phasesPage);
    phasesScroll->setWidgetResizable(true);
    phasesScroll->setFrameShape(QFrame::NoFrame);
    tabs->addTab(phasesScroll, tr("Phases"));
    m_loo = table(tabs);
    m_loo->setEditTriggers(QAbstractItemView::NoEditTriggers);
    m_loo->setToolTip(tr("How well the other samples predict each one: their weights at its "
                         "place and how far their blended phase boundaries land from its own"));
    tabs->addTab(m_loo, tr("Leave one out"));
    m_bindings = table(tabs);
    m_bindings->setEditTriggers(QAbstractItemView::NoEditTriggers);
    m_bindings->setToolTip(tr("The state parameters of the open scripts' agents that drive this "
                              "gesture's adverbs (<AdverbBinding>): while it plays, the adverb "
                              "follows the parameter"));
    tabs->addTab(m_bindings, tr("Bindings"));
    lc->addWidget(tabs, 1);
    vsplit->addWidget(lower);
    vsplit->setStretchFactor(0, 3);
    vsplit->setStretchFactor(1, 2);
    split->addWidget(right);
    split->setStretchFactor(1, 1);
    split->setSizes({110, 400});

    connect(m_gestures, &QListWidget::currentRowChanged, this, [this](int row) {
        if (m_filling) return;
        selectGesture(row);
    });
    auto axesChosen = [this] {
        if (m_filling) return;
        int x = m_xAxis->currentIndex(), y = m_yAxis->currentIndex();
        if (x == y) y = x == m_plot->xAxis() ? m_plot->yAxis() : m_plot->xAxis();
        if (x == y) y = x == 0 ? 1 : 0;
        m_plot->setAxes(x, y);
        fillAxes();
    };
    connect(m_xAxis, &QComboBox::activated, this, axesChosen);
    connect(m_yAxis, &QComboBox::activated, this, axesChosen);
    connect(m_snap, &QCheckBox::toggled, m_plot, &AdverbPlot::setSnap);
    connect(m_plot, &AdverbPlot::probeChanged, this, [this] {
        showWeights();
        for (auto &[adverb, spin] : m_pinSpins) {
            const QSignalBlocker block(spin);
            spin->setValue(double(m_plot->probe()[size_t(adverb)]));
        }
    });
    connect(m_plot, &AdverbPlot::probeChanged, m_preview,
            [this] { m_preview->setProbe(m_plot->probe()); });
    connect(m_previewButton, &QToolButton::clicked, this, [this](bool on) {
        if (on)
            startPreview();
        else
            m_preview->stop();
    });
    connect(m_preview, &GesturePreview::activeChanged, this, [this](bool on) {
        m_previewButton->setChecked(on);
        showPreviewTime();
    });
    connect(m_loop, &QCheckBox::toggled, m_preview, &GesturePreview::setLooping);
    connect(m_scrub, &QSlider::valueChanged, this, [this](int v) {
        m_loop->setChecked(false);
        m_preview->setTime(m_preview->duration() * v / 1000.0);
    });
    connect(m_preview, &GesturePreview::timeChanged, this, &CatalogPane::showPreviewTime);
    connect(m_plot, &AdverbPlot::sampleClicked, this, &CatalogPane::selectSample);
    connect(m_samples, &QTableWidget::itemChanged, this, &CatalogPane::sampleEdited);
    connect(m_samples, &QTableWidget::currentCellChanged, this, [this](int row) {
        if (!m_filling && row >= 0) selectSample(row);
    });
    connect(m_timeline, &PhaseTimeline::phaseSelected, this, &CatalogPane::fillPhaseEditor);
    connect(m_timeline, &PhaseTimeline::message, this, [this](const QString &t) { say(t, false); });
    connect(m_phaseBegin, &QDoubleSpinBox::valueChanged, this, [this] { phaseTimeTyped(false); });
    connect(m_phaseEnd, &QDoubleSpinBox::valueChanged, this, [this] { phaseTimeTyped(true); });
    for (QCheckBox *box : {m_performing, m_vital, m_vitalHold})
        connect(box, &QCheckBox::clicked, this, &CatalogPane::phaseFlagsTyped);
    connect(m_add, &QPushButton::clicked, this, &CatalogPane::chooseAnimation);
    connect(m_duplicate, &QPushButton::clicked, this, [this] { duplicateSample(m_sample); });
    connect(m_remove, &QPushButton::clicked, this, [this] { removeSample(m_sample); });

    if (workspace) {
        m_live = new LiveAdverbs(workspace->playback(), this);
        connect(m_live, &LiveAdverbs::changed, this, &CatalogPane::showLive);
        connect(workspace->playback(), &player::Playback::started, this, &CatalogPane::showLive);
        connect(workspace->playback(), &player::Playback::stopped, this, &CatalogPane::showLive);
        // The scripts' bindings: whenever one of them is checked again.
        auto watchScript = [this](studio::Document *d) {
            if (auto *script = qobject_cast<studio::ScriptDocument *>(d))
                connect(script, &studio::Document::checked, this, &CatalogPane::fillBindings);
        };
        for (studio::Document *d : workspace->documents())
            watchScript(d);
        connect(workspace, &studio::Workspace::documentAdded, this, watchScript);
        connect(workspace, &studio::Workspace::runLoaded, this, &CatalogPane::fillBindings);
        connect(workspace, &studio::Workspace::frontChanged, this, &CatalogPane::showDocument);
        connect(workspace, &studio::Workspace::documentClosing, this, [this](studio::Document *d) {
            if (m_catalog && m_catalog->document() == d) setCatalog(nullptr);
            // After the document goes (it is deleted later): its bindings with it.
            QMetaObject::invokeMethod(this, &CatalogPane::fillBindings, Qt::QueuedConnection);
        });
        connect(workspace, &studio::Workspace::selectionChanged, this,
                [this](const studio::Selection &s) {
                    if (s.gestureSample != m_sample) selectSample(s.gestureSample);
                    followLive();
                });
    }
    refresh();
}

void CatalogPane::showDocument(studio::Document *document)
{
    setCatalog(m_workspace ? m_workspace->catalogOf(document) : nullptr);
}

void CatalogPane::setCatalog(studio::CatalogDocument *catalog)
{
    if (catalog == m_catalog) return;
    const bool wasShown = m_catalog;
    if (m_catalog) m_catalog->disconnect(this);
    m_catalog = catalog;
    m_sample = -1;
    m_plot->setCatalog(catalog);
    m_timeline->setCatalog(catalog);
    m_preview->setCatalog(catalog);
    if (catalog) {
        connect(catalog, &studio::CatalogDocument::catalogChanged, this, &CatalogPane::refresh);
        connect(catalog, &studio::CatalogDocument::validityChanged, this, &CatalogPane::refresh);
        connect(catalog, &studio::CatalogDocument::phasesChanged, this, [this] {
            fillPhases();
            fillLeaveOneOut();
            fillPhaseEditor();
        });
    }
    fillGestures();
    selectGesture(catalog && !catalog->catalog().gestures.empty() ? 0 : -1);
    if (bool(catalog) != wasShown) Q_EMIT catalogShown(bool(catalog));
}

int CatalogPane::gesture() const
{
    const int g = m_plot->gesture();
    return m_catalog && g < int(m_catalog->catalog().gestures.size()) ? g : -1;
}

void CatalogPane::selectGesture(int gesture)
{
    if (!m_catalog || gesture >= int(m_catalog->catalog().gestures.size())) gesture = -1;
    m_plot->setGesture(gesture);
    m_timeline->setGesture(gesture);
    m_preview->setProbe(m_plot->probe());
    m_preview->setGesture(gesture);
    {
        const QSignalBlocker block(m_gestures);
        m_gestures->setCurrentRow(gesture);
    }
    m_sample = -1;
    readAnimations();
    refresh();
    if (m_workspace) m_workspace->selectGestureSample(-1);
    followLive();
}

void CatalogPane::selectSample(int sample)
{
    if (sample >= m_plot->space().sampleCount()) sample = -1;
    m_sample = sample;
    m_plot->setSelectedSample(sample);
    {
        const QSignalBlocker block(m_samples);
        m_filling = true;
        if (sample >= 0)
            m_samples->selectRow(sample);
        else
            m_samples->clearSelection();
        m_filling = false;
    }
    m_duplicate->setEnabled(sample >= 0);
    m_remove->setEnabled(sample >= 0 && m_plot->space().sampleCount() > 1);
    if (m_workspace) m_workspace->selectGestureSample(sample);
}

void CatalogPane::refresh()
{
    // A text edit that took the gesture shown away: the last one left is shown.
    if (m_catalog && m_plot->gesture() >= int(m_catalog->catalog().gestures.size())) {
        m_plot->setGesture(int(m_catalog->catalog().gestures.size()) - 1);
        m_sample = -1;
    }
    const bool valid = m_catalog && m_catalog->isValid();
    if (m_catalog && !valid) {
        const formats::FormatError &e = m_catalog->error();
        m_banner->setText(tr("The text does not read as a gestures file (line %1, column %2: "
                             "%3); the pane shows it as it last read.")
                              .arg(e.line)
                              .arg(e.column)
                              .arg(e.message));
        m_banner->show();
    } else {
        m_banner->hide();
    }
    if (m_catalog && m_gestures->count() != int(m_catalog->catalog().gestures.size()))
        fillGestures();
    else if (m_catalog)
        for (int g = 0; g < m_gestures->count(); ++g)
            m_gestures->item(g)->setText(
                QString::fromStdString(m_catalog->catalog().gestures[size_t(g)].name));
    if (m_plot->gesture() < 0 && m_catalog && !m_catalog->catalog().gestures.empty())
        m_plot->setGesture(0);
    {
        const QSignalBlocker block(m_gestures);
        m_gestures->setCurrentRow(gesture());
    }
    if (m_timeline->gesture() != gesture()) m_timeline->setGesture(gesture());
    if (m_preview->gesture() != gesture()) m_preview->setGesture(gesture());
    m_previewButton->setEnabled(valid && gesture() >= 0);
    fillAxes();
    fillSamples();
    fillPhases();
    fillPhaseEditor();
    fillLeaveOneOut();
    fillBindings();
    showWeights();
    m_add->setEnabled(valid && m_plot->gesture() >= 0);
    if (m_sample >= m_plot->space().sampleCount()) m_sample = -1;
    m_duplicate->setEnabled(valid && m_sample >= 0);
    m_remove->setEnabled(valid && m_sample >= 0 && m_plot->space().sampleCount() > 1);
}

void CatalogPane::fillGestures()
{
    m_filling = true;
    m_gestures->clear();
    if (m_catalog)
        for (const anim::GestureDefinition &g : m_catalog->catalog().gestures) {
            auto *item = new QListWidgetItem(QString::fromStdString(g.name), m_gestures);
            item->setToolTip(QString::fromStdString(g.doc));
        }
    m_gestures->setCurrentRow(m_plot->gesture());
    m_filling = false;
}

void CatalogPane::fillAxes()
{
    const auto &adverbs = m_plot->space().adverbs();
    m_filling = true;
    for (QComboBox *box : {m_xAxis, m_yAxis}) {
        box->clear();
        for (const anim::AdverbDimension &a : adverbs)
            box->addItem(QString::fromStdString(a.name));
    }
    m_xAxis->setCurrentIndex(m_plot->xAxis());
    m_yAxis->setCurrentIndex(m_plot->yAxis());
    m_xAxis->setEnabled(adverbs.size() > 2);
    m_yAxis->setEnabled(adverbs.size() > 2);
    m_filling = false;
    // The adverbs off the axes, pinned at the probe's values: the slice shown.
    while (m_pins->rowCount() > 0)
        m_pins->removeRow(0);
    m_pinSpins.clear();
    for (int d = 0; d < int(adverbs.size()); ++d) {
        if (d == m_plot->xAxis() || d == m_plot->yAxis()) continue;
        const anim::AdverbDimension &a = adverbs[size_t(d)];
        auto *spin = new QDoubleSpinBox;
        spin->setRange(double(a.min), double(a.max));
        spin->setDecimals(3);
        spin->setSingleStep((double(a.max) - a.min) / 20);
        spin->setValue(double(m_plot->probe()[size_t(d)]));
        connect(spin, &QDoubleSpinBox::valueChanged, this, [this, d](double v) {
            std::vector<float> probe = m_plot->probe();
            probe[size_t(d)] = float(v);
            m_plot->setProbe(probe);
        });
        m_pins->addRow(tr("%1 (pinned):").arg(QString::fromStdString(a.name)), spin);
        m_pinSpins.emplace_back(d, spin);
    }
    m_pinBox->setVisible(!m_pinSpins.empty());
}

void CatalogPane::fillSamples()
{
    const AdverbSpace &space = m_plot->space();
    const int g = m_plot->gesture();
    m_filling = true;
    const QSignalBlocker block(m_samples);
    const int columns = space.dimensions() + 1;
    QStringList headers{tr("Animation")};
    for (const anim::AdverbDimension &a : space.adverbs())
        headers << QString::fromStdString(a.name);
    m_samples->setColumnCount(columns);
    m_samples->setHorizontalHeaderLabels(headers);
    m_samples->setRowCount(g >= 0 ? space.sampleCount() : 0);
    for (int s = 0; g >= 0 && s < space.sampleCount(); ++s) {
        const anim::GestureSample &sample =
            m_catalog->catalog().gestures[size_t(g)].samples[size_t(s)];
        auto set = [&](int column, const QString &text) {
            QTableWidgetItem *item = m_samples->item(s, column);
            if (!item) m_samples->setItem(s, column, item = new QTableWidgetItem);
            if (item->text() != text) item->setText(text);
            return item;
        };
        set(0, QString::fromStdString(sample.animation))->setIcon(swatch(s));
        for (int d = 0; d < space.dimensions(); ++d)
            set(d + 1, d < int(sample.position.size()) ? number(double(sample.position[size_t(d)]))
                                                       : QString());
    }
    if (m_sample >= 0 && m_sample < m_samples->rowCount())
        m_samples->selectRow(m_sample);
    else
        m_samples->clearSelection();
    m_samples->resizeColumnToContents(0);
    m_filling = false;
}

void CatalogPane::sampleEdited(QTableWidgetItem *item)
{
    if (m_filling || !m_catalog) return;
    const int s = item->row(), column = item->column();
    if (column == 0) {
        if (!m_catalog->setSampleAnimation(gesture(), s, item->text().trimmed()))
            say(m_catalog->refusal(), false);
        readAnimations();
    } else {
        bool ok = false;
        const double v = item->text().trimmed().toDouble(&ok);
        if (!ok)
            say(tr("'%1' is not a number").arg(item->text()), false);
        else
            setCoordinate(s, column - 1, v);
    }
    fillSamples(); // what the catalog reads as, refused or not
}

bool CatalogPane::setCoordinate(int sample, int adverb, double value)
{
    if (!m_catalog || gesture() < 0) return say(tr("No gesture is shown."), false);
    const auto &g = m_catalog->catalog().gestures[size_t(gesture())];
    if (sample < 0 || sample >= int(g.samples.size()) || adverb < 0 ||
        adverb >= int(g.adverbs.size()))
        return say(tr("No such sample or adverb."), false);
    std::vector<float> position = g.samples[size_t(sample)].position;
    position.resize(g.adverbs.size(), 0.0f);
    position[size_t(adverb)] = float(value);
    if (!m_catalog->moveSample(gesture(), sample, position))
        return say(m_catalog->refusal(), false);
    return say({}, true);
}

bool CatalogPane::freePosition(std::vector<float> &at) const
{
    const auto &g = m_catalog->catalog().gestures[size_t(gesture())];
    auto taken = [&g](const std::vector<float> &p) {
        return std::any_of(g.samples.begin(), g.samples.end(),
                           [&p](const anim::GestureSample &s) { return s.position == p; });
    };
    if (!taken(at)) return true;
    // A grid step away along each axis in turn, either way, inside the ranges.
    for (int step = 1; step <= AdverbPlot::gridSteps(); ++step)
        for (size_t d = 0; d < g.adverbs.size(); ++d)
            for (int sign : {1, -1}) {
                const anim::AdverbDimension &a = g.adverbs[d];
                std::vector<float> p = at;
                p[d] += float(sign * step) * (a.max - a.min) / float(AdverbPlot::gridSteps());
                if (p[d] < a.min || p[d] > a.max || taken(p)) continue;
                at = std::move(p);
                return true;
            }
    return false;
}

QString CatalogPane::animationName(const QString &path, QString *error)
{
    const QFileInfo catalogFile(m_catalog->fileName());
    const QDir folder = catalogFile.absoluteDir();
    if (path.endsWith(u".anim.xml", Qt::CaseInsensitive)) return folder.relativeFilePath(path);
    // Another format: imported, its first clip written beside the gestures file.
    formats::ImportResult imported;
    formats::FormatErrors errors;
    if (!formats::importScene(path, imported, errors)) {
        *error =
            errors.isEmpty() ? tr("%1 could not be imported").arg(path) : errors.front().toString();
        return {};
    }
    if (imported.clips.empty()) {
        *error = tr("%1 holds no animation").arg(QFileInfo(path).fileName());
        return {};
    }
    const QString into =
        folder.exists(QStringLiteral("animations")) ? QStringLiteral("animations/") : QString();
    const QString stem = formats::safeFileStem(QFileInfo(path).completeBaseName());
    QString name = into + stem + QStringLiteral(".anim.xml");
    for (int i = 2; folder.exists(name); ++i)
        name = into + stem + QStringLiteral("_%1.anim.xml").arg(i);
    if (!formats::writeAnimation(folder.filePath(name), imported.clips.front(), errors)) {
        *error =
            errors.isEmpty() ? tr("%1 could not be written").arg(name) : errors.front().toString();
        return {};
    }
    if (imported.clips.size() > 1)
        m_message = tr("%1 holds %2 animations; the first, %3, was imported.")
                        .arg(QFileInfo(path).fileName())
                        .arg(imported.clips.size())
                        .arg(QString::fromStdString(imported.clips.front().name));
    return name;
}

bool CatalogPane::addSampleFrom(const QString &path)
{
    if (!m_catalog || gesture() < 0) return say(tr("No gesture is shown."), false);
    if (m_catalog->fileName().isEmpty())
        return say(tr("Save the gestures file first: samples are named relative to it."), false);
    std::vector<float> at = m_plot->probe();
    if (!freePosition(at)) return say(tr("There is no free place near the probe."), false);
    m_message.clear();
    QString error;
    const QString name = animationName(path, &error);
    if (name.isEmpty()) return say(error, false);
    const QString note = m_message;
    if (!m_catalog->addSample(gesture(), name, at)) return say(m_catalog->refusal(), false);
    readAnimations();
    selectSample(m_plot->space().sampleCount() - 1);
    return say(note.isEmpty() ? tr("Added %1.").arg(name) : note, true);
}

bool CatalogPane::duplicateSample(int sample)
{
    if (!m_catalog || gesture() < 0 || sample < 0 ||
        sample >= int(m_catalog->catalog().gestures[size_t(gesture())].samples.size()))
        return say(tr("Select a sample to duplicate."), false);
    const anim::GestureSample s =
        m_catalog->catalog().gestures[size_t(gesture())].samples[size_t(sample)];
    std::vector<float> at = s.position;
    if (!freePosition(at)) return say(tr("There is no free place beside the sample."), false);
    if (!m_catalog->addSample(gesture(), QString::fromStdString(s.animation), at))
        return say(m_catalog->refusal(), false);
    selectSample(m_plot->space().sampleCount() - 1);
    return say({}, true);
}

bool CatalogPane::removeSample(int sample)
{
    if (!m_catalog || gesture() < 0) return say(tr("No gesture is shown."), false);
    if (!m_catalog->removeSample(gesture(), sample)) return say(m_catalog->refusal(), false);
    selectSample(-1);
    return say({}, true);
}

void CatalogPane::chooseAnimation()
{
    if (!m_catalog) return;
    const QString folder = QFileInfo(m_catalog->fileName()).absolutePath();
    const QString path = QFileDialog::getOpenFileName(
        this, tr("Add a sample from an animation file"), folder,
        tr("Animations (*.anim.xml *.bvh *.fbx *.gltf *.glb *.dae);;Native animations "
           "(*.anim.xml);;All files (*)"));
    if (!path.isEmpty()) addSampleFrom(path);
}

bool CatalogPane::say(const QString &text, bool ok)
{
    m_message = text;
    if (!text.isEmpty()) Q_EMIT message(text);
    return ok;
}

void CatalogPane::readAnimations()
{
    // The phases are in the samples' animation files: given to the catalog document once.
    if (!m_catalog || gesture() < 0 || m_catalog->fileName().isEmpty()) return;
    const QDir folder = QFileInfo(m_catalog->fileName()).absoluteDir();
    for (const anim::GestureSample &s : m_catalog->catalog().gestures[size_t(gesture())].samples) {
        const QString name = QString::fromStdString(s.animation);
        if (m_catalog->phases(name) || m_catalog->animations().contains(name)) continue;
        QFile file(folder.filePath(name));
        if (file.open(QIODevice::ReadOnly))
            m_catalog->setAnimationText(name, QString::fromUtf8(file.readAll()));
    }
}

void CatalogPane::fillPhases()
{
    m_phases->clear();
    const int g = gesture();
    if (!m_catalog || g < 0) {
        m_phases->setRowCount(0);
        m_phases->setColumnCount(0);
        return;
    }
    const auto &samples = m_catalog->catalog().gestures[size_t(g)].samples;
    QStringList names;
    for (int s = 0; s < int(samples.size()); ++s)
        if (const auto *phases = m_catalog->samplePhases(g, s))
            for (const anim::Phase &p : *phases)
                if (!names.contains(QString::fromStdString(p.name)))
                    names << QString::fromStdString(p.name);
    m_phases->setColumnCount(int(names.size()) + 1);
    m_phases->setHorizontalHeaderLabels(QStringList{tr("Sample")} + names);
    m_phases->setRowCount(int(samples.size()));
    for (int s = 0; s < int(samples.size()); ++s) {
        const QString animation = QString::fromStdString(samples[size_t(s)].animation);
        auto *label = new QTableWidgetItem(swatch(s), animation);
        m_phases->setItem(s, 0, label);
        const auto *phases = m_catalog->samplePhases(g, s);
        if (!phases) {
            const formats::FormatError e = m_catalog->animationError(animation);
            label->setToolTip(e.message.isEmpty() ? tr("not read") : e.toString());
            continue;
        }
        for (const anim::Phase &p : *phases) {
            QString text =
                QStringLiteral("%1-%2 s").arg(number(double(p.begin)), number(double(p.end)));
            if (p.performing) text += tr(", performing");
            if (p.vital) text += tr(", vital");
            if (p.vitalHold) text += tr(", vital hold");
            m_phases->setItem(s, int(names.indexOf(QString::fromStdString(p.name))) + 1,
                              new QTableWidgetItem(text));
        }
    }
    m_phases->resizeColumnsToContents();
}

void CatalogPane::fillLeaveOneOut()
{
    const AdverbSpace &space = m_plot->space();
    const int g = gesture(), n = g >= 0 ? space.sampleCount() : 0;
    m_loo->clear();
    m_loo->setColumnCount(3);
    m_loo->setHorizontalHeaderLabels(
        {tr("Sample"), tr("Phase boundaries off by"), tr("Predicted by (weights of the others)")});
    m_loo->setRowCount(n < 2 ? 0 : n);
    if (n < 2) return;
    const auto &samples = m_catalog->catalog().gestures[size_t(g)].samples;
    std::vector<float> w;
    for (int s = 0; s < n; ++s) {
        m_loo->setItem(
            s, 0,
            new QTableWidgetItem(swatch(s), QString::fromStdString(samples[size_t(s)].animation)));
        space.leaveOneOut(s, w);
        QStringList parts;
        std::vector<int> order;
        for (int i = 0; i < n; ++i)
            if (i != s) order.push_back(i);
        std::sort(order.begin(), order.end(),
                  [&w](int a, int b) { return w[size_t(a)] > w[size_t(b)]; });
        for (int i : order)
            if (w[size_t(i)] >= 0.005f)
                parts << QStringLiteral("%1 %2 %")
                             .arg(QFileInfo(QString::fromStdString(samples[size_t(i)].animation))
                                      .fileName()
                                      .remove(QStringLiteral(".anim.xml")))
                             .arg(100.0 * double(w[size_t(i)]), 0, 'f', 0);
        m_loo->setItem(s, 2, new QTableWidgetItem(parts.join(QStringLiteral(", "))));
        // The others' phase boundaries blended with those weights, against its own.
        const auto *own = m_catalog->samplePhases(g, s);
        QString off = tr("phases not read");
        if (own) {
            const std::vector<float> mine = boundaries(*own);
            std::vector<double> blended(mine.size(), 0.0);
            bool aligned = true;
            for (int i = 0; i < n && aligned; ++i) {
                if (i == s || w[size_t(i)] == 0) continue;
                const auto *theirs = m_catalog->samplePhases(g, i);
                if (!theirs || theirs->size() != own->size()) {
                    aligned = false;
                    break;
                }
                const std::vector<float> b = boundaries(*theirs);
                for (size_t k = 0; k < b.size(); ++k)
                    blended[k] += double(w[size_t(i)]) * b[k];
            }
            double worst = 0;
            for (size_t k = 0; k < mine.size(); ++k)
                worst = std::max(worst, std::abs(blended[k] - mine[k]));
            off = aligned ? tr("%1 s at most").arg(worst, 0, 'f', 3) : tr("phases do not align");
        }
        m_loo->setItem(s, 1, new QTableWidgetItem(off));
    }
    m_loo->resizeColumnToContents(0);
    m_loo->resizeColumnToContents(1);
}

void CatalogPane::showWeights()
{
    const AdverbSpace &space = m_plot->space();
    QStringList labels;
    if (m_catalog && gesture() >= 0)
        for (const anim::GestureSample &s :
             m_catalog->catalog().gestures[size_t(gesture())].samples)
            labels << QFileInfo(QString::fromStdString(s.animation))
                          .fileName()
                          .remove(QStringLiteral(".anim.xml"));
    if (space.sampleCount() != labels.size()) labels.clear();
    m_bars->setWeights(labels, labels.isEmpty() ? std::vector<float>{} : m_plot->probeWeights());
    m_timeline->setWeights(m_bars->weights());
    QStringList probe;
    for (int d = 0; d < space.dimensions(); ++d)
        probe << QStringLiteral("%1 %2").arg(
            QString::fromStdString(space.adverbs()[size_t(d)].name),
            number(double(m_plot->probe()[size_t(d)])));
    m_probeLabel->setText(
        space.dimensions() ? tr("Weights at the probe (%1):").arg(probe.join(QStringLiteral(", ")))
                           : QString());
}

} // namespace mpml3d::editor
