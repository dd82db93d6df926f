#pragma once

#include "plot/graph.h"

#include <QHash>
#include <QObject>
#include <QPolygonF>
#include <QProcess>
#include <QRectF>
#include <QSet>
#include <QStringList>

#include <memory>
#include <optional>

namespace mpml3d::editor::graph {

/// Where dot routed one edge: a B-spline (its first point, then three per cubic segment)
/// in scene coordinates (y down), and the arrowheads' tips where it has them.
struct EdgeRoute
{
    QPolygonF spline;
    std::optional<QPointF> head;  ///< the tip at the target ("e," in dot's pos)
    std::optional<QPointF> tail;  ///< the tip at the source ("s,")
    std::optional<QPointF> label; ///< where dot put the edge's label (its centre)
};

/// A laid-out graph, by key so that it carries over to the graph of a later check: node
/// boxes, the frames of tasks and containers (their clusters) and of lanes ("lane:M" for
/// manager M), edge routes. Scene coordinates: dot's points, y pointing down.
struct Layout
{
    QRectF bounds;
    QHash<QString, QRectF> nodes;    ///< by GraphNode::key
    QHash<QString, QRectF> frames;   ///< by the task's or container's key, and "lane:M"
    QHash<QString, EdgeRoute> edges; ///< by edgeKey()
    bool empty() const { return nodes.isEmpty(); }
};

/// An edge's identity across checks: its ends' keys ("?" for the missing end of a broken
/// one, which also has its reference as written), kind, point and subaction, and which of
/// the edges with all those equal it is ("#2").
QStringList edgeKeys(const plot::Graph &graph);

/// The node keys of a graph: what decides whether it needs a new layout.
QSet<QString> nodeKeySet(const plot::Graph &graph);

/// `graph` with the insides of the tasks and containers in `collapsed` (by key) left out:
/// the edges to and from what is left out go to the collapsed node instead (loops and
/// duplicates dropped), broken edges stay. `hidden`, if given, receives for each collapsed
/// key how many nodes it hides.
plot::Graph collapseGraph(const plot::Graph &graph, const QSet<QString> &collapsed,
                          QHash<QString, int> *hidden = nullptr);

/// Up to this many nodes the layout also ranks by the Contains edges (dot takes about ten
/// times as long with them).
inline constexpr size_t kContainsEdgesUpTo = 300;

/// The DOT text the view lays out: plot::toDot (node names "n<index>", the missing end of
/// broken edge k "u<k>"), with the Contains edges for a graph of up to kContainsEdgesUpTo
/// nodes.
QString layoutDot(const plot::Graph &graph, const plot::Plot &plot);

/// Reads dot's `-Tjson0` output for `graph` (laid out from DOT whose node names are
/// "n<index>"): the layout, or nullopt with the reason in `error`. Pure; runs on a worker.
std::optional<Layout> parseJson0(const QByteArray &json, const plot::Graph &graph, QString *error);

/// Moves `next` so that the nodes it shares with `previous` sit, on average, where they sat
/// there: a relayout after nodes were added or removed keeps the picture in place.
void anchorTo(Layout &next, const Layout &previous);

/// Runs Graphviz `dot -Tjson0` as a separate process (its crashes and state stay there)
/// and parses its output on a worker thread; the GUI thread never waits. A newer request
/// supersedes an older one (its result is dropped).
class Layouter : public QObject
{
    Q_OBJECT

public:
    explicit Layouter(QObject *parent = nullptr);
    ~Layouter() override;

    /// The dot program (default: "dot" on the PATH).
    void setProgram(const QString &program) { m_program = program; }
    /// Lays out `graph` from `dot` (its DOT text); laidOut() or failed() follows.
    void start(const plot::Graph &graph, const QString &dot);
    bool busy() const { return m_process != nullptr || m_parsing > 0; }

Q_SIGNALS:
    void laidOut(const mpml3d::editor::graph::Layout &layout);
    /// The layout could not be made: dot is missing, crashed or said no (its message).
    void failed(const QString &message);

private:
    void finishProcess(QProcess *p, quint64 generation, int exitCode, QProcess::ExitStatus s);

    QString m_program = QStringLiteral("dot");
    QProcess *m_process = nullptr;
    plot::Graph m_graph; ///< the graph being laid out
    quint64 m_generation = 0;
    int m_parsing = 0;
    std::shared_ptr<bool> m_alive = std::make_shared<bool>(true);
};

} // namespace mpml3d::editor::graph
