#include "graphview.h"

#include "documents/livevalidator.h"
#include "player/playback.h"
#include "workspace/workspace.h"

#include <QFileDialog>
#include <QHBoxLayout>
#include <QHelpEvent>
#include <QKeyEvent>
#include <QLabel>
#include <QLineEdit>
#include <QListWidget>
#include <QPainter>
#include <QSplitter>
#include <QSvgGenerator>
#include <QToolBar>
#include <QToolTip>
#include <QVBoxLayout>
#include <QWheelEvent>

#include <cmath>

namespace mpml3d::editor::graph {

using plot::GraphEdge;
using plot::GraphNode;

namespace {

constexpr int kFlashMs = 700;
constexpr int kLitMs = 500;
/// Beyond this many nodes the tasks start collapsed (a 200-task script reads as its tasks).
constexpr size_t kCollapseAbove = 400;

QIcon legendIcon(const EdgeStyle &s)
{
    QPixmap pm(44, 14);
    pm.fill(Qt::transparent);
    QPainter p(&pm);
    p.setRenderHint(QPainter::Antialiasing);
    p.setPen(QPen(s.colour, s.width, s.dash));
    p.drawLine(QPointF(2, 7), QPointF(34, 7));
    p.setPen(QPen(s.colour, 1));
    p.setBrush(s.colour);
    switch (s.head) {
    case EdgeStyle::Head::None:
        break;
    case EdgeStyle::Head::Tee:
        p.drawRect(QRectF(36, 2, 2.5, 10));
        break;
    case EdgeStyle::Head::Normal:
        p.drawPolygon(QPolygonF({{42, 7}, {33, 3}, {33, 11}}));
    }
    return QIcon(pm);
}

} // namespace

// --- ZoomView ---------------------------------------------------------------------------

void ZoomView::zoomBy(qreal factor)
{
    const qreal z = zoom() * factor;
    if (z < 0.02 || z > 8) return;
    scale(factor, factor);
}

void ZoomView::fit()
{
    if (!scene() || scene()->items().isEmpty()) return;
    fitInView(scene()->sceneRect(), Qt::KeepAspectRatio);
    // A large graph fitted whole is unreadable: no smaller than the readable zoom, showing
    // its start (the left, where the plot begins).
    constexpr qreal kReadable = 0.7, kLargest = 1.25;
    if (zoom() > kLargest) setTransform(QTransform::fromScale(kLargest, kLargest));
    if (zoom() < kReadable) {
        setTransform(QTransform::fromScale(kReadable, kReadable));
        const QRectF r = scene()->sceneRect();
        // The top left, where the lanes and the plot begin.
        centerOn(r.topLeft() +
                 QPointF(viewport()->width(), viewport()->height()) / 2.0 / kReadable);
    }
}

void ZoomView::wheelEvent(QWheelEvent *e)
{
    const QPoint d = e->angleDelta();
    if (d.y() == 0 || (e->modifiers() & Qt::ShiftModifier)) {
        QGraphicsView::wheelEvent(e); // horizontal scrolling
        return;
    }
    zoomBy(std::pow(1.0015, d.y()));
    e->accept();
}

bool ZoomView::viewportEvent(QEvent *e)
{
    if (e->type() == QEvent::ToolTip && toolTipAt) {
        auto *h = static_cast<QHelpEvent *>(e);
        const QString text = toolTipAt(mapToScene(h->pos()));
        if (text.isEmpty())
            QToolTip::hideText();
        else
            QToolTip::showText(h->globalPos(), text, this);
        return true;
    }
    return QGraphicsView::viewportEvent(e);
}

// --- GraphView --------------------------------------------------------------------------

GraphView::GraphView(studio::Workspace *workspace, QWidget *parent)
    : QWidget(parent), m_workspace(workspace), m_scene(new GraphScene(this)),
      m_view(new ZoomView(m_scene)), m_search(new QLineEdit), m_status(new QLabel),
      m_running(new QListWidget), m_legend(new QListWidget),
      m_timeline(new TimelineWidget(workspace)), m_layouter(new Layouter(this))
{
    m_view->setRenderHints(QPainter::Antialiasing | QPainter::TextAntialiasing);
    m_view->setDragMode(QGraphicsView::ScrollHandDrag);
    m_view->setTransformationAnchor(QGraphicsView::AnchorUnderMouse);
    m_view->setViewportUpdateMode(QGraphicsView::MinimalViewportUpdate);
    m_view->setBackgroundBrush(Qt::white);
    m_view->toolTipAt = [this](QPointF at) {
        for (QGraphicsItem *i : m_scene->items(at))
            if (auto *n = dynamic_cast<NodeItem *>(i)) return toolTipOf(n->node().key);
        for (QGraphicsItem *i : m_scene->items(at))
            if (auto *e = dynamic_cast<EdgeItem *>(i)) return e->toolTip();
        return QString();
    };
    m_view->installEventFilter(this);

    auto *bar = new QToolBar;
    bar->setIconSize(QSize(16, 16));
    bar->addAction(tr("Fit"), this, [this] { m_view->fit(); })->setToolTip(tr("Fit the graph (F)"));
    bar->addAction(tr("+"), this, [this] { m_view->zoomBy(1.25); })
        ->setToolTip(tr("Zoom in (Ctrl++)"));
    bar->addAction(tr("−"), this, [this] { m_view->zoomBy(0.8); })
        ->setToolTip(tr("Zoom out (Ctrl+-)"));
    bar->addSeparator();
    bar->addAction(tr("Collapse all"), this, [this] { collapseAll(true); });
    bar->addAction(tr("Expand all"), this, [this] { collapseAll(false); });
    bar->addSeparator();
    m_search->setPlaceholderText(tr("Find a node (Ctrl+F)"));
    m_search->setClearButtonEnabled(true);
    m_search->setMaximumWidth(220);
    bar->addWidget(m_search);
    bar->addSeparator();
    bar->addAction(tr("SVG…"), this,
                   [this] {
                       const QString p = QFileDialog::getSaveFileName(this, tr("Export the graph"),
                                                                      {}, tr("SVG (*.svg)"));
                       QString error;
                       if (!p.isEmpty() && !exportSvg(p, &error)) setStatus(error);
                   })
        ->setToolTip(tr("Export the graph as SVG"));
    bar->addAction(tr("PNG…"), this,
                   [this] {
                       const QString p = QFileDialog::getSaveFileName(this, tr("Export the graph"),
                                                                      {}, tr("PNG (*.png)"));
                       QString error;
                       if (!p.isEmpty() && !exportPng(p, &error)) setStatus(error);
                   })
        ->setToolTip(tr("Export the graph as PNG"));
    buildDebugUi(bar);
    connect(m_search, &QLineEdit::textChanged, this, [this](const QString &t) { search(t); });
    connect(m_search, &QLineEdit::returnPressed, this, [this] {
        // Enter goes on to the next match.
        const QList<NodeItem *> found = m_scene->find(m_search->text());
        if (found.isEmpty()) return;
        m_searchIndex = (m_searchIndex + 1) % int(found.size());
        m_view->centerOn(found[m_searchIndex]);
    });

    m_status->setWordWrap(true);
    m_status->setStyleSheet(QStringLiteral("QLabel { background: #fff8e1; padding: 4px; }"));
    m_status->hide();
    m_legend->setFlow(QListView::LeftToRight);
    m_legend->setWrapping(true);
    m_legend->setResizeMode(QListView::Adjust);
    m_legend->setMaximumHeight(64);
    m_legend->setSelectionMode(QAbstractItemView::NoSelection);
    m_legend->setIconSize(QSize(44, 14));
    m_legend->setObjectName(QStringLiteral("graphLegend"));
    for (const plot::GraphLegendEntry &l : plot::graphLegend()) {
        auto *item = new QListWidgetItem(legendIcon(qtEdgeStyle(l.kind, l.point, l.broken)), l.name,
                                         m_legend);
        item->setToolTip(l.broken ? l.description + tr(" Click a broken edge to go to the problem.")
                                  : l.description);
    }

    auto *left = new QWidget;
    auto *column = new QVBoxLayout(left);
    column->setContentsMargins(0, 0, 0, 0);
    column->setSpacing(0);
    column->addWidget(bar);
    column->addWidget(m_status);
    column->addWidget(m_view, 1);
    column->addWidget(m_timeline);
    column->addWidget(m_legend);
    auto *right = new QWidget;
    auto *rightColumn = new QVBoxLayout(right);
    rightColumn->setContentsMargins(2, 2, 2, 2);
    rightColumn->addWidget(new QLabel(tr("Running now")));
    rightColumn->addWidget(m_running);
    m_running->setObjectName(QStringLiteral("runningNow"));
    auto *split = new QSplitter;
    split->addWidget(left);
    split->addWidget(right);
    split->setStretchFactor(0, 5);
    split->setStretchFactor(1, 1);
    auto *outer = new QHBoxLayout(this);
    outer->setContentsMargins(0, 0, 0, 0);
    outer->addWidget(split);
    connect(m_running, &QListWidget::itemActivated, this,
            [this](QListWidgetItem *i) { jumpTo(i->data(Qt::UserRole).toString()); });
    connect(m_running, &QListWidget::itemClicked, this,
            [this](QListWidgetItem *i) { jumpTo(i->data(Qt::UserRole).toString()); });

    connect(m_layouter, &Layouter::laidOut, this, &GraphView::laidOut);
    connect(m_layouter, &Layouter::failed, this, [this](const QString &message) {
        m_pendingKeys.clear();
        setStatus(message);
        Q_EMIT layoutFailed(message);
    });
    connect(m_scene, &GraphScene::nodeClicked, m_workspace, &studio::Workspace::selectActivity);
    connect(m_scene, &GraphScene::brokenEdgeClicked, this, [this](const script::Span &span) {
        if (m_shown && m_document) m_workspace->reveal(m_document, m_shown->byteOffset(span.begin));
    });
    connect(m_scene, &GraphScene::toggleRequested, this,
            [this](const QString &key) { setCollapsed(key, !m_collapsed.contains(key)); });
    connect(m_workspace, &studio::Workspace::frontChanged, this, [this](studio::Document *d) {
        setDocument(qobject_cast<studio::ScriptDocument *>(d));
    });
    connect(m_workspace, &studio::Workspace::selectionChanged, this, &GraphView::selectionChanged);

    player::Playback *playback = m_workspace->playback();
    m_playback = playback;
    playback->addObserver(&m_live);
    connect(m_workspace, &studio::Workspace::aboutToPlay, this, [this] {
        // A rewind plays the same run again: its events (stopped, not only done) give the
        // states, as they did the first time.
        m_live.setPlot(m_workspace->seeking() ? m_live.plot() : nullptr);
    });
    connect(m_workspace, &studio::Workspace::runLoaded, this, &GraphView::runLoaded);
    // A seek's steps show their states, not a flash of everything they did.
    connect(playback, &player::Playback::stepped, this,
            [this] { applyLive(!m_workspace->seeking()); });
    connect(playback, &player::Playback::stopped, this, [this] { applyLive(); });
    m_animation.setInterval(40);
    connect(&m_animation, &QTimer::timeout, this, &GraphView::animate);
    m_clock.start();
    setDocument(qobject_cast<studio::ScriptDocument *>(m_workspace->front()));
    if (playback->loaded() && m_workspace->playingCheck()) runLoaded(); // opened mid-run
}

GraphView::~GraphView()
{
    if (m_playback) m_playback->removeObserver(&m_live);
}

bool GraphView::eventFilter(QObject *watched, QEvent *e)
{
    if (watched == m_view &&
        (e->type() == QEvent::ShortcutOverride || e->type() == QEvent::KeyPress)) {
        auto *k = static_cast<QKeyEvent *>(e);
        const bool ctrl = k->modifiers() & Qt::ControlModifier;
        const int key = k->key();
        const bool ours =
            (!ctrl && key == Qt::Key_F) || (ctrl && (key == Qt::Key_F || key == Qt::Key_Plus ||
                                                     key == Qt::Key_Equal || key == Qt::Key_Minus));
        if (!ours) return false;
        e->accept();
        if (e->type() == QEvent::ShortcutOverride) return true;
        if (key == Qt::Key_F && !ctrl)
            m_view->fit();
        else if (key == Qt::Key_F) {
            m_search->setFocus();
            m_search->selectAll();
        } else
            m_view->zoomBy(key == Qt::Key_Minus ? 0.8 : 1.25);
        return true;
    }
    return QWidget::eventFilter(watched, e);
}

QString GraphView::status() const
{
    return m_statusText;
}

bool GraphView::current() const
{
    return m_shown && m_shown == m_check;
}

void GraphView::setStatus(const QString &text)
{
    m_statusText = text;
    m_status->setText(text);
    m_status->setVisible(!text.isEmpty());
}

void GraphView::setDocument(studio::ScriptDocument *document)
{
    if (document == m_document) return;
    if (m_document) m_document->disconnect(this);
    m_document = document;
    disconnect(m_breakpointsChanged);
    if (studio::BreakpointSet *set = breakpoints())
        m_breakpointsChanged =
            connect(set, &studio::BreakpointSet::changed, this, &GraphView::showBreakpoints);
    showBreakpoints();
    m_check.reset();
    m_fitted = false;
    m_collapseDecided = false;
    m_collapsed.clear();
    if (!document) {
        m_scene->clearGraph();
        m_shown.reset();
        return;
    }
    connect(document, &studio::Document::checked, this, &GraphView::showCheck);
    if (document->lastCheck()) showCheck(document->lastCheck());
}

void GraphView::showCheck(const std::shared_ptr<const Validation> &check)
{
    if (!check || !check->result.plot) return;
    m_check = check;
    m_full = plot::buildGraph(*check->result.plot);
    if (!m_collapseDecided) {
        m_collapseDecided = true;
        if (m_full.nodes.size() > kCollapseAbove)
            for (const GraphNode &n : m_full.nodes)
                if (n.kind == GraphNode::Kind::Task) m_collapsed.insert(n.key);
    }
    m_hidden.clear();
    m_graph = collapseGraph(m_full, m_collapsed, &m_hidden);
    const QSet<QString> keys = nodeKeySet(m_graph);
    if (!m_layout.empty() && keys == m_layoutKeys) {
        // The same nodes: the same places (spans, labels and badges are new).
        rebuild();
        return;
    }
    if (keys == m_pendingKeys) return; // that layout is on its way
    m_pendingKeys = keys;
    setStatus(tr("Laying out the graph…"));
    m_layouter->start(m_graph, layoutDot(m_graph, *check->result.plot));
}

void GraphView::laidOut(const Layout &layout)
{
    ++m_layoutCount;
    Layout next = layout;
    if (!m_layout.empty()) anchorTo(next, m_layout);
    m_layout = std::move(next);
    m_layoutKeys = m_pendingKeys;
    m_pendingKeys.clear();
    setStatus({});
    if (nodeKeySet(m_graph) == m_layoutKeys)
        rebuild();
    else if (m_check) // the text changed again meanwhile
        showCheck(m_check);
}

void GraphView::rebuild()
{
    if (!m_check) return;
    const plot::Plot &plot = *m_check->result.plot;
    QStringList managers;
    for (const plot::Manager &m : plot.managers())
        managers << m.name.toString();
    m_scene->setGraph(m_full, m_graph, m_layout, managers, m_hidden);
    const QString text = m_check->text;
    m_scene->setDiagnostics(m_check->result.diagnostics, [&text](const Diagnostic &d) {
        return utf16Index(text, d.range.start.offset);
    });
    m_scene->selectElement(m_workspace->selection().activity);
    for (NodeItem *n : m_scene->nodes())
        n->setState(m_live.state(n->node().key));
    if (!m_search->text().isEmpty()) m_scene->find(m_search->text());
    m_shown = m_check;
    showBreakpoints();
    if (!m_fitted) {
        m_fitted = true;
        m_view->fit();
    }
    updateRunningList();
    Q_EMIT shown();
}

void GraphView::setCollapsed(const QString &key, bool collapsed)
{
    if (collapsed == m_collapsed.contains(key)) return;
    if (collapsed)
        m_collapsed.insert(key);
    else
        m_collapsed.remove(key);
    if (m_check) showCheck(m_check);
}

void GraphView::collapseAll(bool collapsed)
{
    m_collapsed.clear();
    if (collapsed)
        for (const GraphNode &n : m_full.nodes)
            if (n.kind == GraphNode::Kind::Task) m_collapsed.insert(n.key);
    m_collapseDecided = true;
    if (m_check) showCheck(m_check);
}

int GraphView::search(const QString &text)
{
    const QList<NodeItem *> found = m_scene->find(text);
    if (!found.isEmpty()) m_view->centerOn(found.front());
    return int(found.size());
}

void GraphView::jumpTo(const QString &key)
{
    NodeItem *n = m_scene->nodeByKey(key);
    if (!n) { // hidden in a collapsed task: the node that holds it
        const plot::Graph &g = m_live.graph();
        for (int i = m_live.nodeOfKey(key); i >= 0 && !n; i = g.nodes[size_t(i)].parent)
            n = m_scene->nodeByKey(g.nodes[size_t(i)].key);
    }
    if (!n) return;
    m_view->centerOn(n);
    m_workspace->selectActivity(n->node().id);
}

QString GraphView::toolTipOf(const QString &key) const
{
    const NodeItem *item = m_scene->nodeByKey(key);
    if (!item) return {};
    const GraphNode &n = item->node();
    QStringList lines;
    QString head = n.label;
    if (n.kind == GraphNode::Kind::Task) head += tr(" (task, priority %1)").arg(n.priority);
    const LiveState state = m_live.state(key);
    if (m_live.plot()) head += QStringLiteral(": ") + liveStateName(state);
    lines << head;
    // Why, from the playing plot (its ids) and a snapshot of the player now.
    player::Player *player = m_workspace->playback()->player();
    std::optional<player::Player::Snapshot> snapshot;
    if (player && m_live.plot()) snapshot = player->snapshot();
    QString why;
    if (m_live.plot()) {
        if (const int i = m_live.nodeOfKey(key); i >= 0)
            why = whyText(*m_live.plot(), m_live.graph(), i, state, snapshot ? &*snapshot : nullptr,
                          m_live.preemptedBy(key));
    } else if (m_shown) {
        why = whyText(*m_shown->result.plot, m_graph, item->index(), state, nullptr);
    }
    if (!why.isEmpty()) lines << why;
    if (!item->breakpointText().isEmpty()) lines << item->breakpointText();
    if (!item->toolTip().isEmpty()) lines << item->toolTip();
    if (item->hiddenCount() > 0)
        lines << tr("Collapsed (%1 inside): double click to expand.").arg(item->hiddenCount());
    return lines.join(u'\n');
}

QStringList GraphView::runningNow() const
{
    return m_live.running();
}

void GraphView::selectionChanged(const studio::Selection &selection)
{
    m_scene->selectElement(selection.activity);
    if (NodeItem *n =
            selection.activity >= 0 ? m_scene->nodeOfElement(selection.activity) : nullptr)
        m_view->ensureVisible(n, 40, 40);
}

void GraphView::runLoaded()
{
    if (m_workspace->seeking() && m_live.plot()) {
        applyLive(false); // what the run played again did, without flashing all of it
        for (NodeItem *n : m_scene->nodes()) { // nodes idle again too
            n->setState(m_live.state(n->node().key));
            n->setFlash(0);
        }
        for (EdgeItem *e : m_scene->edges())
            e->setLit(0);
        m_flashUntil.clear();
        m_litUntil.clear();
        updateRunningList();
        return;
    }
    const auto check = m_workspace->playingCheck();
    m_live.setPlot(check ? check->result.plot : nullptr);
    if (player::Player *p = m_workspace->playback()->player()) m_live.setSnapshot(p->snapshot());
    for (NodeItem *n : m_scene->nodes())
        n->setState(m_live.state(n->node().key));
    applyLive();
}

void GraphView::applyLive(bool animated)
{
    const LiveModel::Changes c = m_live.take();
    if (c.empty()) return;
    bool runningChanged = false;
    for (auto it = c.states.cbegin(); it != c.states.cend(); ++it) {
        if (NodeItem *n = m_scene->nodeByKey(it.key())) {
            runningChanged =
                runningChanged || n->state() == LiveState::Running || *it == LiveState::Running;
            n->setState(*it);
        } else {
            runningChanged = true; // a hidden action: the list still shows it
        }
    }
    const qint64 now = m_clock.elapsed();
    if (!animated) {
        if (runningChanged) updateRunningList();
        return;
    }
    for (const QString &k : c.fired)
        if (NodeItem *n = m_scene->nodeByKey(k)) {
            m_flashUntil.insert(k, now + kFlashMs);
            n->setFlash(1);
        }
    for (const QString &k : c.links)
        if (EdgeItem *e = m_scene->edgeByKey(k)) {
            m_litUntil.insert(k, now + kLitMs);
            e->setLit(1);
        }
    if ((!m_flashUntil.isEmpty() || !m_litUntil.isEmpty()) && !m_animation.isActive())
        m_animation.start();
    if (runningChanged) updateRunningList();
}

void GraphView::animate()
{
    const qint64 now = m_clock.elapsed();
    for (auto it = m_flashUntil.begin(); it != m_flashUntil.end();) {
        NodeItem *n = m_scene->nodeByKey(it.key());
        const qreal level = std::clamp(qreal(*it - now) / kFlashMs, 0.0, 1.0);
        if (n) n->setFlash(level);
        it = level <= 0 || !n ? m_flashUntil.erase(it) : std::next(it);
    }
    for (auto it = m_litUntil.begin(); it != m_litUntil.end();) {
        EdgeItem *e = m_scene->edgeByKey(it.key());
        const qreal level = std::clamp(qreal(*it - now) / kLitMs, 0.0, 1.0);
        if (e) e->setLit(level);
        it = level <= 0 || !e ? m_litUntil.erase(it) : std::next(it);
    }
    if (m_flashUntil.isEmpty() && m_litUntil.isEmpty()) m_animation.stop();
}

void GraphView::updateRunningList()
{
    // Only the entries that come or go change: the list is rebuilt by no step.
    const QStringList now = m_live.running();
    const QSet<QString> keep(now.cbegin(), now.cend());
    for (int row = m_running->count(); row-- > 0;)
        if (!keep.contains(m_running->item(row)->data(Qt::UserRole).toString()))
            delete m_running->takeItem(row);
    const plot::Graph &g = m_live.graph();
    int row = 0;
    for (const QString &key : now) {
        if (row < m_running->count() &&
            m_running->item(row)->data(Qt::UserRole).toString() == key) {
            ++row;
            continue;
        }
        const int i = m_live.nodeOfKey(key);
        const GraphNode &n = g.nodes[size_t(i)];
        auto *item = new QListWidgetItem(
            n.kind == GraphNode::Kind::Task ? n.label : QStringLiteral("    ") + n.label);
        item->setData(Qt::UserRole, key);
        m_running->insertItem(row++, item);
    }
}

bool GraphView::exportSvg(const QString &path, QString *error)
{
    if (m_scene->items().isEmpty()) {
        if (error) *error = tr("There is no graph to export.");
        return false;
    }
    const QRectF r = m_scene->sceneRect();
    QSvgGenerator svg;
    svg.setFileName(path);
    svg.setSize(r.size().toSize());
    svg.setViewBox(QRectF(QPointF(0, 0), r.size()));
    svg.setTitle(tr("Plot graph"));
    QPainter p;
    if (!p.begin(&svg)) {
        if (error) *error = tr("Could not write %1.").arg(path);
        return false;
    }
    m_scene->render(&p, QRectF(QPointF(0, 0), r.size()), r);
    p.end();
    return true;
}

bool GraphView::exportPng(const QString &path, QString *error)
{
    if (m_scene->items().isEmpty()) {
        if (error) *error = tr("There is no graph to export.");
        return false;
    }
    const QRectF r = m_scene->sceneRect();
    const qreal scale = std::min(2.0, 12000.0 / std::max(r.width(), r.height()));
    QImage image((r.size() * scale).toSize(), QImage::Format_ARGB32_Premultiplied);
    image.fill(Qt::white);
    QPainter p(&image);
    p.setRenderHints(QPainter::Antialiasing | QPainter::TextAntialiasing);
    m_scene->render(&p, QRectF(QPointF(0, 0), r.size() * scale), r);
    p.end();
    if (!image.save(path, "PNG")) {
        if (error) *error = tr("Could not write %1.").arg(path);
        return false;
    }
    return true;
}

} // namespace mpml3d::editor::graph
