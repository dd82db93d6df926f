#include "editor/curves/curvesview.h"

#include "anim/quat.h"
#include "editor/curves/transitioncapture.h"
#include "formats/characterloader.h"
#include "formats/resourcecache.h"
#include "player/playback.h"
#include "player/player.h"
#include "workspace/workspace.h"

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QImage>
#include <QLabel>
#include <QLineEdit>
#include <QPainter>
#include <QPushButton>
#include <QSaveFile>
#include <QScrollArea>
#include <QScrollBar>
#include <QSplitter>
#include <QTableWidget>
#include <QTreeWidget>
#include <QVBoxLayout>

#include <algorithm>
#include <cmath>

namespace mpml3d::curves {

using anim::CurveQuantity;
using anim::TransitionVariant;

QColor variantColor(TransitionVariant v)
{
    // Okabe-Ito: told apart with the common colour blindnesses too.
    switch (v) {
    case TransitionVariant::C0:
        return QColor(0xE6, 0x9F, 0x00);
    case TransitionVariant::C1:
        return QColor(0x56, 0xB4, 0xE9);
    case TransitionVariant::C1A:
        return QColor(0x00, 0x9E, 0x73);
    case TransitionVariant::C1AL:
        return QColor(0x00, 0x72, 0xB2);
    case TransitionVariant::C1ALS:
        return QColor(0xCC, 0x79, 0xA7);
    case TransitionVariant::LinearFade:
        return QColor(0xD5, 0x5E, 0x00);
    case TransitionVariant::Inertialization:
        return QColor(0x44, 0x44, 0x44);
    }
    return Qt::black;
}

namespace {

int variantIndex(TransitionVariant v)
{
    for (size_t i = 0; i < std::size(anim::kAllVariants); ++i)
        if (anim::kAllVariants[i] == v) return int(i);
    return 0;
}

std::vector<CurveQuantity> quantitiesOf(CurvesView::Show show)
{
    switch (show) {
    case CurvesView::Show::Quaternion:
        return {CurveQuantity::QuatW, CurveQuantity::QuatX, CurveQuantity::QuatY,
                CurveQuantity::QuatZ};
    case CurvesView::Show::Euler:
        return {CurveQuantity::EulerX, CurveQuantity::EulerY, CurveQuantity::EulerZ};
    case CurvesView::Show::AngleFromRest:
        return {CurveQuantity::AngleFromRest};
    case CurvesView::Show::AngularSpeed:
        return {CurveQuantity::AngularSpeed};
    case CurvesView::Show::Translation:
        return {CurveQuantity::TranslationX, CurveQuantity::TranslationY,
                CurveQuantity::TranslationZ};
    case CurvesView::Show::LinearSpeed:
        return {CurveQuantity::LinearSpeed};
    }
    return {};
}

bool isSpeed(CurveQuantity q)
{
    return q == CurveQuantity::AngularSpeed || q == CurveQuantity::LinearSpeed;
}

QString qs(std::string_view s)
{
    return QString::fromUtf8(s.data(), qsizetype(s.size()));
}

/// Table columns.
enum Column { Joint, Channel, Variant, Di, Dmax, Gap, Over, OverPercent, JumpS, JumpE, Columns };

} // namespace

CurvesView::CurvesView(studio::Workspace *workspace, QWidget *parent)
    : QWidget(parent), m_workspace(workspace), m_capture(new TransitionCapture(this))
{
    auto *top = new QVBoxLayout(this);
    top->setContentsMargins(2, 2, 2, 2);
    // The controls scroll sideways in a narrow dock rather than widen the window.
    auto *controls = new QWidget;
    auto *rows = new QVBoxLayout(controls);
    rows->setContentsMargins(0, 0, 0, 0);
    auto *caseRow = new QHBoxLayout;
    m_from = new QComboBox;
    m_from->setObjectName(QStringLiteral("from"));
    m_adverbs = new QLineEdit;
    m_adverbs->setPlaceholderText(tr("adverbs a=v,..."));
    m_cut = new QDoubleSpinBox;
    m_cut->setRange(0, 3600);
    m_cut->setDecimals(3);
    m_cut->setSingleStep(0.05);
    m_cut->setSuffix(tr(" s"));
    m_cut->setValue(0.5);
    m_to = new QComboBox;
    m_to->setObjectName(QStringLiteral("to"));
    m_captured = new QComboBox;
    m_captured->setObjectName(QStringLiteral("captured"));
    m_captured->setToolTip(tr("The last transitions the selected agent played"));
    caseRow->addWidget(new QLabel(tr("From")));
    caseRow->addWidget(m_from, 1);
    caseRow->addWidget(m_adverbs, 1);
    caseRow->addWidget(new QLabel(tr("cut at")));
    caseRow->addWidget(m_cut);
    caseRow->addWidget(new QLabel(tr("to")));
    caseRow->addWidget(m_to, 1);
    caseRow->addWidget(new QLabel(tr("or played")));
    caseRow->addWidget(m_captured, 2);
    rows->addLayout(caseRow);
    auto *showRow = new QHBoxLayout;
    m_show = new QComboBox;
    m_show->addItems({tr("Quaternion w x y z"), tr("Euler angles (filtered)"),
                      tr("Angle from rest"), tr("Angular speed"), tr("Translation x y z"),
                      tr("Linear speed")});
    m_layout = new QComboBox;
    m_layout->addItems({tr("Overlay"), tr("Normalised"), tr("Stacked")});
    m_layout->setToolTip(tr("Normalised: each curve's junction interval [C_S, C_E] maps to "
                            "[0, 1], so an overshoot reads as a fraction of the gap"));
    showRow->addWidget(m_show);
    showRow->addWidget(m_layout);
    for (TransitionVariant v : anim::kAllVariants) {
        auto *box = new QCheckBox(qs(anim::variantName(v)));
        box->setChecked(true);
        QPalette pal = box->palette();
        pal.setColor(QPalette::WindowText, variantColor(v));
        box->setPalette(pal);
        m_variants.push_back(box);
        showRow->addWidget(box);
        connect(box, &QCheckBox::toggled, this, [this] { replot(); });
    }
    showRow->addStretch();
    auto button = [&](const QString &text, auto fn) {
        auto *b = new QPushButton(text);
        b->setAutoDefault(false);
        connect(b, &QPushButton::clicked, this, fn);
        showRow->addWidget(b);
        return b;
    };
    button(tr("Frame all"), [this] { m_plot->frameAll(); });
    button(tr("Frame transition"), [this] {
        m_plot->frameSelection();
    })->setToolTip(tr("Frame the transitions (F); A frames all"));
    button(tr("CSV..."), [this] {
        const QString path =
            QFileDialog::getSaveFileName(this, tr("Export CSV"), QString(), tr("CSV (*.csv)"));
        if (!path.isEmpty()) exportCsv(path);
    });
    button(tr("PNG..."), [this] {
        const QString path =
            QFileDialog::getSaveFileName(this, tr("Export PNG"), QString(), tr("PNG (*.png)"));
        if (!path.isEmpty()) exportPng(path);
    });
    rows->addLayout(showRow);
    for (QComboBox *c : controls->findChildren<QComboBox *>()) {
        c->setSizeAdjustPolicy(QComboBox::AdjustToMinimumContentsLengthWithIcon);
        c->setMinimumContentsLength(c == m_captured ? 18 : c == m_show ? 18 : 8);
    }
    auto *scroll = new QScrollArea;
    scroll->setWidget(controls);
    scroll->setWidgetResizable(true);
    scroll->setFrameShape(QFrame::NoFrame);
    scroll->setVerticalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
    scroll->setHorizontalScrollBarPolicy(Qt::ScrollBarAsNeeded);
    scroll->setFixedHeight(controls->sizeHint().height() +
                           scroll->horizontalScrollBar()->sizeHint().height());
    top->addWidget(scroll);

    auto *split = new QSplitter(Qt::Horizontal);
    auto *left = new QWidget;
    auto *leftLayout = new QVBoxLayout(left);
    leftLayout->setContentsMargins(0, 0, 0, 0);
    m_search = new QLineEdit;
    m_search->setPlaceholderText(tr("Search joints"));
    m_search->setClearButtonEnabled(true);
    m_tree = new QTreeWidget;
    m_tree->setHeaderHidden(true);
    m_tree->setIndentation(10);
    m_tree->setSelectionMode(QAbstractItemView::ExtendedSelection);
    leftLayout->addWidget(m_search);
    leftLayout->addWidget(m_tree);
    auto *right = new QSplitter(Qt::Vertical);
    m_plot = new CurvePlot;
    m_table = new QTableWidget(0, Columns);
    m_table->setHorizontalHeaderLabels({tr("Joint"), tr("Channel"), tr("Variant"), tr("d_i (s)"),
                                        tr("d_max (s)"), tr("Gap (° | mm)"),
                                        tr("Overshoot (° | mm)"), tr("Overshoot (% gap)"),
                                        tr("Jump J_S"), tr("Jump J_E")});
    m_table->horizontalHeaderItem(JumpS)->setToolTip(
        tr("rad/s for rotations, m/s for translations"));
    m_table->horizontalHeaderItem(JumpE)->setToolTip(
        tr("rad/s for rotations, m/s for translations"));
    m_table->setEditTriggers(QAbstractItemView::NoEditTriggers);
    m_table->setSelectionBehavior(QAbstractItemView::SelectRows);
    m_table->verticalHeader()->hide();
    m_table->setSortingEnabled(true);
    auto *worst = new QPushButton(tr("Worst first"));
    worst->setAutoDefault(false);
    worst->setToolTip(tr("Sort the table by the overshoot beyond the junction interval"));
    connect(worst, &QPushButton::clicked, this, &CurvesView::sortByWorst);
    showRow->addWidget(worst);
    // The panes may shrink to nearly nothing in a small window (the dock shares its
    // height with the text).
    m_plot->setMinimumSize(200, 60);
    m_table->setMinimumSize(1, 1);
    m_tree->setMinimumSize(1, 1);
    // Buttons and check boxes keep their text; the scroll bar comes instead.
    for (QAbstractButton *b : controls->findChildren<QAbstractButton *>()) {
        b->ensurePolished();
        b->setMinimumWidth(b->sizeHint().width());
    }
    right->addWidget(m_plot);
    right->addWidget(m_table);
    right->setStretchFactor(0, 3);
    right->setStretchFactor(1, 1);
    right->setSizes({640, 260});
    split->addWidget(left);
    split->addWidget(right);
    split->setStretchFactor(1, 4);
    top->addWidget(split, 1);

    auto changed = [this] {
        m_capturedShown = -1;
        rebuild();
    };
    connect(m_from, &QComboBox::currentIndexChanged, this, changed);
    connect(m_to, &QComboBox::currentIndexChanged, this, changed);
    connect(m_adverbs, &QLineEdit::editingFinished, this, changed);
    connect(m_cut, &QDoubleSpinBox::valueChanged, this, changed);
    connect(m_captured, &QComboBox::activated, this,
            [this](int i) { showCaptured(m_captured->itemData(i).toInt()); });
    connect(m_show, &QComboBox::currentIndexChanged, this, [this] {
        replot();
        m_plot->frameAll();
    });
    connect(m_layout, &QComboBox::currentIndexChanged, this, [this] {
        replot();
        m_plot->frameAll();
    });
    connect(m_search, &QLineEdit::textChanged, this, &CurvesView::setJointFilter);
    connect(m_tree, &QTreeWidget::itemSelectionChanged, this, [this] {
        replot();
        m_plot->frameAll();
        if (m_syncing || !m_workspace) return;
        QTreeWidgetItem *i = m_tree->currentItem();
        if (i && i->isSelected() && !m_entity.isEmpty()) {
            m_syncing = true;
            m_workspace->selectJoint(m_entity, i->text(0));
            m_syncing = false;
        }
    });
    connect(m_table, &QTableWidget::cellClicked, this, [this](int row, int) {
        if (QTableWidgetItem *i = m_table->item(row, Joint)) selectJoints({i->text()});
    });
    connect(m_plot, &CurvePlot::cursorMoved, this, &CurvesView::setTime);
    connect(m_capture, &TransitionCapture::captured, this, [this](const QString &entity) {
        if (entity == m_entity) fillCaptured();
    });
    if (m_workspace) {
        m_playback = m_workspace->playback();
        m_playback->addObserver(m_capture);
        connect(m_workspace, &studio::Workspace::selectionChanged, this,
                &CurvesView::selectionFromWorkspace);
        connect(m_workspace, &studio::Workspace::aboutToPlay, this, [this] {
            m_capture->clear();
            fillCaptured();
        });
        // A gestures file shown while nothing plays: its character, on no agent.
        connect(m_workspace, &studio::Workspace::frontChanged, this, [this](studio::Document *d) {
            if (!d || m_workspace->playback()->loaded() || !m_workspace->catalogOf(d)) return;
            formats::FormatErrors errors;
            if (auto c = m_workspace->resourceCache()->character(d->path(), errors))
                setCharacter(QString(), std::move(c));
        });
        connect(m_workspace, &studio::Workspace::runLoaded, this, [this] {
            player::Player *p = m_workspace->playback()->player();
            if (!p || p->bodies().isEmpty()) return;
            const QString agent = p->bodies().contains(m_workspace->selection().entity)
                                      ? m_workspace->selection().entity
                                      : p->bodies().first();
            setCharacter(agent, p->character(agent));
        });
    }
}

CurvesView::~CurvesView()
{
    if (m_playback) m_playback->removeObserver(m_capture);
}

void CurvesView::setCharacter(const QString &entity,
                              std::shared_ptr<const formats::LoadedCharacter> character)
{
    const bool same = character && m_character && character->character == m_character->character;
    m_entity = entity;
    m_character = std::move(character);
    if (same) return;
    m_syncing = true;
    fillGestures();
    fillJoints();
    m_syncing = false;
    fillCaptured();
    rebuild();
    // Something to see at once: the joint with the largest overshoot.
    const anim::ChannelMetrics *worst = nullptr;
    for (const anim::ChannelMetrics &m : m_metrics)
        if (!m.translation && (!worst || m.overshoot > worst->overshoot)) worst = &m;
    if (worst) selectJoints({QString::fromStdString(m_study->skeleton()[worst->joint].name)});
    m_plot->frameAll();
}

void CurvesView::fillGestures()
{
    const QSignalBlocker a(m_from), b(m_to);
    const QString from = m_from->currentText(), to = m_to->currentText();
    m_from->clear();
    m_to->clear();
    m_to->addItem(QStringLiteral("rest"));
    if (!m_character) return;
    const anim::Character &c = *m_character->character;
    for (int g = 0; g < c.gestureCount(); ++g) {
        m_from->addItem(QString::fromStdString(c.verb(g)->name()));
        m_to->addItem(QString::fromStdString(c.verb(g)->name()));
    }
    if (m_from->findText(from) >= 0) m_from->setCurrentText(from);
    if (m_to->findText(to) >= 0) m_to->setCurrentText(to);
}

void CurvesView::fillJoints()
{
    m_tree->clear();
    if (!m_character) return;
    const anim::Skeleton &sk = m_character->character->skeleton();
    std::vector<QTreeWidgetItem *> items(size_t(sk.size()), nullptr);
    for (int j = 0; j < sk.size(); ++j) {
        const QString name = QString::fromStdString(sk[j].name);
        QTreeWidgetItem *item = sk[j].parent >= 0
                                    ? new QTreeWidgetItem(items[size_t(sk[j].parent)], {name})
                                    : new QTreeWidgetItem(m_tree, {name});
        item->setData(0, Qt::UserRole, j);
        items[size_t(j)] = item;
    }
    m_tree->expandAll();
}

void CurvesView::fillCaptured()
{
    m_captured->clear();
    const auto &kept = m_capture->of(m_entity);
    m_captured->addItem(kept.empty() ? tr("(none played yet)") : tr("(choose)"), -1);
    for (int i = int(kept.size()) - 1; i >= 0; --i) {
        const CapturedTransition &c = kept[size_t(i)];
        m_captured->addItem(QStringLiteral("%1 s  %2 → %3  (%4)")
                                .arg(c.time, 0, 'f', 2)
                                .arg(c.from, c.to, qs(anim::variantName(c.transition.variant()))),
                            i);
    }
}

void CurvesView::setCase(const QString &from, const QString &adverbs, double cut, const QString &to)
{
    {
        const QSignalBlocker a(m_from), b(m_to), c(m_cut), d(m_adverbs);
        m_from->setCurrentText(from);
        m_to->setCurrentText(to);
        m_cut->setValue(cut);
        m_adverbs->setText(adverbs);
    }
    m_capturedShown = -1;
    rebuild();
    m_plot->frameAll();
}

bool CurvesView::showCaptured(int index)
{
    const auto &kept = m_capture->of(m_entity);
    if (index < 0 || size_t(index) >= kept.size() || !m_character) return false;
    m_capturedShown = index;
    rebuild();
    m_plot->frameAll();
    return true;
}

void CurvesView::rebuild()
{
    m_study.reset();
    m_samples.clear();
    m_metrics.clear();
    if (m_character) {
        const anim::Character &c = *m_character->character;
        anim::TransitionCase tc;
        const auto &kept = m_capture->of(m_entity);
        if (m_capturedShown >= 0 && size_t(m_capturedShown) < kept.size()) {
            tc = caseOf(kept[size_t(m_capturedShown)], c, {});
        } else if (const int g = c.findGesture(m_from->currentText().toStdString()); g >= 0) {
            tc.from = c.verb(g);
            // "a=v,..." or values in order; what does not parse keeps the default.
            std::vector<float> values;
            for (const anim::AdverbDimension &a : tc.from->definition().adverbs)
                values.push_back(a.defaultValue);
            const QStringList parts = m_adverbs->text().split(u',', Qt::SkipEmptyParts);
            for (qsizetype i = 0; i < parts.size(); ++i) {
                const QString part = parts[i].trimmed();
                const qsizetype eq = part.indexOf(u'=');
                size_t dim = size_t(i);
                if (eq >= 0) {
                    const std::string name = part.left(eq).trimmed().toStdString();
                    dim = values.size();
                    for (size_t d = 0; d < values.size(); ++d)
                        if (tc.from->definition().adverbs[d].name == name) dim = d;
                }
                bool ok = false;
                const float v = (eq >= 0 ? part.mid(eq + 1) : part).trimmed().toFloat(&ok);
                if (ok && dim < values.size()) values[dim] = v;
            }
            tc.fromAdverbs = values;
            tc.cut = float(m_cut->value());
            if (const int h = c.findGesture(m_to->currentText().toStdString());
                h >= 0 && m_to->currentIndex() > 0)
                tc.to = c.verb(h);
        }
        if (tc.from || tc.played) {
            m_study = std::make_unique<anim::TransitionStudy>(c.skeleton(), c.restPose(), tc);
            anim::SampleOptions options;
            options.rate = 240;
            m_samples = anim::sampleTransition(*m_study, anim::kAllVariants, options);
            m_metrics = anim::transitionMetrics(*m_study, anim::kAllVariants);
        }
    }
    float longest = 0;
    for (const anim::VariantSamples &s : m_samples)
        longest = std::max(longest, s.duration);
    m_plot->setFocusRange(-0.05f * longest, 1.05f * longest);
    fillTable();
    replot();
    setTime(m_plot->cursorTime());
}

std::vector<TransitionVariant> CurvesView::shownVariants() const
{
    std::vector<TransitionVariant> v;
    for (size_t i = 0; i < m_variants.size(); ++i)
        if (m_variants[i]->isChecked()) v.push_back(anim::kAllVariants[i]);
    return v;
}

void CurvesView::replot()
{
    PlotContent content;
    const Show show = Show(m_show->currentIndex());
    const Layout layout = Layout(m_layout->currentIndex());
    const std::vector<CurveQuantity> quantities = quantitiesOf(show);
    const std::vector<TransitionVariant> variants = shownVariants();
    std::vector<int> joints;
    for (QTreeWidgetItem *i : m_tree->selectedItems())
        joints.push_back(i->data(0, Qt::UserRole).toInt());
    std::sort(joints.begin(), joints.end());
    if (!m_study || m_samples.empty()) {
        m_plot->setContent(std::move(content));
        return;
    }
    const anim::Skeleton &sk = m_study->skeleton();
    const anim::Pose &rest = m_study->rest();
    std::vector<std::shared_ptr<const std::vector<float>>> times;
    for (const anim::VariantSamples &s : m_samples)
        times.push_back(std::make_shared<const std::vector<float>>(s.times));
    int lane = 0;
    if (layout != Layout::Stacked) content.lanes << QString();
    content.lines.push_back({0, palette().text().color(), QStringLiteral("J_S")});
    for (TransitionVariant v : variants) {
        const anim::VariantSamples &s = m_samples[size_t(variantIndex(v))];
        content.lines.push_back(
            {s.duration, variantColor(v), QStringLiteral("J_E ") + qs(anim::variantName(v))});
    }
    std::vector<float> values;
    for (int j : joints) {
        const int firstLane = int(content.lanes.size());
        for (CurveQuantity q : quantities) {
            if (layout == Layout::Stacked) {
                lane = int(content.lanes.size());
                content.lanes << QString::fromStdString(sk[j].name) + QStringLiteral("  ") +
                                     qs(anim::quantityName(q));
            }
            bool banded = false;
            for (TransitionVariant v : variants) {
                const anim::VariantSamples &s = m_samples[size_t(variantIndex(v))];
                const anim::Transition &tr = m_study->transition(v);
                anim::curveValues(s, j, q, rest.rotations[size_t(j)], values);
                PlotSeries series;
                series.name = QStringLiteral("%1 %2 %3")
                                  .arg(QString::fromStdString(sk[j].name),
                                       qs(anim::quantityName(q)), qs(anim::variantName(v)));
                series.color = variantColor(v);
                series.lane = lane;
                series.joint = j;
                series.variant = int(v);
                series.quantity = int(q);
                series.times = times[size_t(variantIndex(v))];
                const float cs = values[size_t(s.transitionBegin)],
                            ce = values[size_t(s.successorBegin - 1)];
                float scale = 1, offset = 0;
                if (layout == Layout::Normalised) {
                    float lo = cs, hi = ce;
                    if (std::abs(hi - lo) < 1e-6f) {
                        const auto [mn, mx] = std::minmax_element(values.begin(), values.end());
                        lo = *mn;
                        hi = *mx > *mn ? *mx : *mn + 1;
                    }
                    scale = 1 / (hi - lo);
                    offset = -lo * scale;
                    for (float &x : values)
                        x = x * scale + offset;
                }
                const float bs = cs * scale + offset, be = ce * scale + offset;
                series.values = values;
                if (!isSpeed(q)) {
                    if (!banded) { // the band of the first variant shown
                        banded = true;
                        content.bands.push_back(
                            {lane, 0, s.duration, bs, be, QColor(120, 120, 120, 40)});
                    }
                    content.markers.push_back({lane, 0, bs, series.color, PlotMarker::Circle, {}});
                    content.markers.push_back(
                        {lane, s.duration, be, series.color, PlotMarker::Circle, {}});
                }
                // Flagged: where the channel is farther than 1 degree (1 cm) from the junction
                // interval, as the metrics measure it.
                {
                    const bool rotation = anim::isRotationQuantity(q);
                    series.flagged.assign(values.size(), 0);
                    const int a = s.transitionBegin, e = s.successorBegin - 1;
                    for (int k = a; k <= e; ++k)
                        series.flagged[size_t(k)] =
                            rotation ? anim::distanceFromArc(s.rotation(j, k), s.rotation(j, a),
                                                             s.rotation(j, e)) > glm::radians(1.0f)
                                     : anim::distanceFromSegment(s.translation(j, k),
                                                                 s.translation(j, a),
                                                                 s.translation(j, e)) > 0.01f;
                }
                // Control points b0..b3 of the Bezier variants, where the quantity has them.
                const bool quat = q <= CurveQuantity::QuatZ;
                if (!tr.targetPlays() && v != TransitionVariant::C1ALS &&
                    (quat || q == CurveQuantity::AngleFromRest)) {
                    for (const anim::RotationCurve &c : tr.rotationCurves()) {
                        if (c.joint != j) continue;
                        const glm::quat ref = s.rotation(j, s.transitionBegin);
                        for (int k = 0; k < 4; ++k) {
                            const glm::quat b = anim::alignTo(ref, c.b[k]);
                            const int comp = int(q) - int(CurveQuantity::QuatW);
                            const float y = quat ? (comp == 0   ? b.w
                                                    : comp == 1 ? b.x
                                                    : comp == 2 ? b.y
                                                                : b.z)
                                                 : glm::degrees(anim::angleBetween(
                                                       b, rest.rotations[size_t(j)]));
                            content.markers.push_back({lane, s.duration * float(k) / 3,
                                                       y * scale + offset, series.color,
                                                       PlotMarker::Square,
                                                       (k == 1 || k == 2) && v == variants.front()
                                                           ? QStringLiteral("b%1").arg(k)
                                                           : QString()});
                        }
                    }
                }
                // Jumps at the junctions and the worst overshoot, flagged on the first
                // component's curve.
                if (q == quantities.front()) {
                    for (const anim::ChannelMetrics &m : m_metrics) {
                        if (m.joint != j || m.variant != v ||
                            m.translation !=
                                (show == Show::Translation || show == Show::LinearSpeed))
                            continue;
                        auto valueAt = [&](int k) { return series.values[size_t(k)]; };
                        if (m.jumpStart > 0.5f)
                            content.markers.push_back(
                                {lane, 0, valueAt(s.transitionBegin), QColor(220, 30, 30),
                                 PlotMarker::Triangle,
                                 QStringLiteral("Δv %1").arg(double(m.jumpStart), 0, 'g', 3)});
                        if (m.jumpEnd > 0.5f)
                            content.markers.push_back(
                                {lane, s.duration, valueAt(s.successorBegin - 1),
                                 QColor(220, 30, 30), PlotMarker::Triangle,
                                 QStringLiteral("Δv %1").arg(double(m.jumpEnd), 0, 'g', 3)});
                        if (m.overshootPercent > 10 && m.overshoot > glm::radians(1.0f)) {
                            const auto &t = *series.times;
                            const size_t k = size_t(std::lower_bound(t.begin() + s.transitionBegin,
                                                                     t.begin() + s.successorBegin,
                                                                     m.overshootTime) -
                                                    t.begin());
                            content.markers.push_back(
                                {lane, m.overshootTime, series.values[std::min(k, t.size() - 1)],
                                 QColor(220, 30, 30), PlotMarker::Triangle,
                                 QStringLiteral("+%1° (%2 %)")
                                     .arg(double(glm::degrees(m.overshoot)), 0, 'f', 1)
                                     .arg(double(m.overshootPercent), 0, 'f', 0)});
                        }
                    }
                }
                content.series.push_back(std::move(series));
            }
        }
        // d_i beside d_max in the lane (stacked) or the first series' name.
        if (layout == Layout::Stacked && !variants.empty()) {
            const anim::Transition &tr = m_study->transition(variants.front());
            for (const anim::RotationCurve &c : tr.rotationCurves())
                if (c.joint == j)
                    content.lanes[firstLane] += QStringLiteral("   d_i %1 s / d_max %2 s (%3)")
                                                    .arg(double(c.d), 0, 'f', 3)
                                                    .arg(double(tr.duration()), 0, 'f', 3)
                                                    .arg(qs(anim::variantName(tr.variant())));
        }
    }
    if (layout != Layout::Stacked && joints.size() == 1 && !variants.empty()) {
        const anim::Transition &tr = m_study->transition(variants.front());
        for (const anim::RotationCurve &c : tr.rotationCurves())
            if (c.joint == joints.front())
                content.lanes[0] = QString::fromStdString(sk[c.joint].name) +
                                   QStringLiteral("   d_i %1 s / d_max %2 s (%3)")
                                       .arg(double(c.d), 0, 'f', 3)
                                       .arg(double(tr.duration()), 0, 'f', 3)
                                       .arg(qs(anim::variantName(tr.variant())));
    }
    if (content.lanes.isEmpty()) content.lanes << QString();
    const float t0 = m_plot->timeBegin(), t1 = m_plot->timeEnd();
    m_plot->setContent(std::move(content));
    m_plot->setTimeRange(t0, t1);
}

void CurvesView::fillTable()
{
    m_table->setSortingEnabled(false);
    m_table->setRowCount(int(m_metrics.size()));
    const anim::Skeleton *sk = m_study ? &m_study->skeleton() : nullptr;
    auto number = [](double v) {
        auto *i = new QTableWidgetItem;
        i->setData(Qt::DisplayRole, std::round(v * 1000) / 1000);
        i->setTextAlignment(Qt::AlignRight | Qt::AlignVCenter);
        return i;
    };
    for (int r = 0; r < int(m_metrics.size()); ++r) {
        const anim::ChannelMetrics &m = m_metrics[size_t(r)];
        const double unit = m.translation ? 1000.0 : 180.0 / M_PI;
        m_table->setItem(r, Joint,
                         new QTableWidgetItem(QString::fromStdString((*sk)[m.joint].name)));
        m_table->setItem(r, Channel,
                         new QTableWidgetItem(m.translation ? tr("translation") : tr("rotation")));
        auto *variant = new QTableWidgetItem(qs(anim::variantName(m.variant)));
        variant->setForeground(variantColor(m.variant));
        m_table->setItem(r, Variant, variant);
        m_table->setItem(r, Di, number(m.channelDuration));
        m_table->setItem(r, Dmax, number(m.duration));
        m_table->setItem(r, Gap, number(m.gap * unit));
        m_table->setItem(r, Over, number(m.overshoot * unit));
        m_table->setItem(r, OverPercent,
                         m.overshootPercent < 0 ? new QTableWidgetItem(QStringLiteral("-"))
                                                : number(m.overshootPercent));
        m_table->setItem(r, JumpS, number(m.jumpStart));
        m_table->setItem(r, JumpE, number(m.jumpEnd));
    }
    m_table->setSortingEnabled(true);
    m_table->resizeColumnsToContents();
}

void CurvesView::sortByWorst()
{
    m_table->sortItems(Over, Qt::DescendingOrder);
}

void CurvesView::setShow(Show show)
{
    m_show->setCurrentIndex(int(show));
}

void CurvesView::setPlotLayout(Layout layout)
{
    m_layout->setCurrentIndex(int(layout));
}

void CurvesView::setVariantShown(TransitionVariant variant, bool shown)
{
    m_variants[size_t(variantIndex(variant))]->setChecked(shown);
}

void CurvesView::selectJoints(const QStringList &names)
{
    {
        const QSignalBlocker block(m_tree);
        m_tree->clearSelection();
        QTreeWidgetItem *first = nullptr;
        for (const QString &n : names) {
            const auto found = m_tree->findItems(n, Qt::MatchExactly | Qt::MatchRecursive);
            for (QTreeWidgetItem *i : found) {
                i->setSelected(true);
                if (!first) first = i;
            }
        }
        if (first) {
            m_tree->setCurrentItem(first, 0, QItemSelectionModel::NoUpdate);
            m_tree->scrollToItem(first);
        }
    }
    Q_EMIT m_tree->itemSelectionChanged();
}

QStringList CurvesView::selectedJoints() const
{
    QStringList names;
    for (QTreeWidgetItem *i : m_tree->selectedItems())
        names << i->text(0);
    return names;
}

void CurvesView::setJointFilter(const QString &text)
{
    if (m_search->text() != text) m_search->setText(text);
    // An item shows when it or one of its descendants matches.
    std::function<bool(QTreeWidgetItem *)> filter = [&](QTreeWidgetItem *i) {
        bool any = text.isEmpty() || i->text(0).contains(text, Qt::CaseInsensitive);
        for (int c = 0; c < i->childCount(); ++c)
            any = filter(i->child(c)) || any;
        i->setHidden(!any);
        return any;
    };
    for (int t = 0; t < m_tree->topLevelItemCount(); ++t)
        filter(m_tree->topLevelItem(t));
}

void CurvesView::selectionFromWorkspace(const studio::Selection &s)
{
    if (m_syncing) return;
    // Another agent of the run: its character, its transitions.
    if (player::Player *p = m_workspace->playback()->player();
        p && !s.entity.isEmpty() && s.entity != m_entity && p->bodies().contains(s.entity)) {
        m_syncing = true;
        setCharacter(s.entity, p->character(s.entity));
        m_syncing = false;
    }
    if (s.entity != m_entity || s.joint.isEmpty()) return;
    if (selectedJoints() == QStringList{s.joint}) return;
    m_syncing = true;
    selectJoints({s.joint});
    m_syncing = false;
}

void CurvesView::setTime(float t)
{
    m_plot->setCursorTime(t);
    if (!m_study) return;
    const std::vector<TransitionVariant> v = shownVariants();
    anim::Pose pose = m_study->rest();
    m_study->evaluate(v.empty() ? TransitionVariant::C1AL : v.front(), t, pose);
    Q_EMIT poseAt(m_entity, pose);
}

bool CurvesView::exportCsv(const QString &path, QString *error) const
{
    QByteArray out("variant,joint,quantity,t,value\n");
    for (const PlotSeries &s : m_plot->content().series) {
        const QByteArray prefix =
            QByteArray(anim::variantName(TransitionVariant(s.variant)).data()) + ',' +
            (m_study ? QByteArray::fromStdString(m_study->skeleton()[s.joint].name)
                     : QByteArray()) +
            ',' + QByteArray(anim::quantityName(CurveQuantity(s.quantity)).data()) + ',';
        for (size_t k = 0; k < s.values.size(); ++k)
            out += prefix + QByteArray::number(double((*s.times)[k]), 'g', 7) + ',' +
                   QByteArray::number(double(s.values[k]), 'g', 7) + '\n';
    }
    QSaveFile f(path);
    if (!f.open(QIODevice::WriteOnly) || f.write(out) != out.size() || !f.commit()) {
        if (error) *error = f.errorString();
        return false;
    }
    return true;
}

bool CurvesView::exportPng(const QString &path, QString *error)
{
    const qreal dpr = std::max<qreal>(1, devicePixelRatioF());
    QImage image(m_plot->size() * dpr, QImage::Format_ARGB32_Premultiplied);
    image.setDevicePixelRatio(dpr);
    {
        QPainter p(&image);
        m_plot->render(p, m_plot->rect());
    }
    QSaveFile f(path);
    if (!f.open(QIODevice::WriteOnly) || !image.save(&f, "PNG") || !f.commit()) {
        if (error) *error = f.errorString();
        return false;
    }
    return true;
}

} // namespace mpml3d::curves
