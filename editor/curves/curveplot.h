#pragma once

#include <QColor>
#include <QImage>
#include <QPolygonF>
#include <QWidget>

#include <memory>
#include <vector>

namespace mpml3d::curves {

/// One curve: values over ascending times (equal times allowed: a step), in a lane.
struct PlotSeries
{
    QString name;
    QColor color;
    int lane = 0;
    int joint = -1, variant = -1, quantity = -1; ///< what it shows, for its owner's lookups
    std::shared_ptr<const std::vector<float>> times;
    std::vector<float> values; ///< one per time
    /// Samples flagged as outside the natural range (drawn thick and red under the curve);
    /// empty: none.
    std::vector<char> flagged;
};

/// A point mark: a junction (circle), a control point (square), a flag (triangle).
struct PlotMarker
{
    enum Shape { Circle, Square, Triangle };
    int lane = 0;
    float t = 0, y = 0;
    QColor color;
    Shape shape = Circle;
    QString label;
};

/// A vertical line across every lane (J_S, J_E of a variant).
struct PlotLine
{
    float t = 0;
    QColor color;
    QString label;
};

/// A shaded rectangle in a lane: the junction interval [C_S, C_E] over the transition.
struct PlotBand
{
    int lane = 0;
    float t0 = 0, t1 = 0, y0 = 0, y1 = 0;
    QColor color;
};

/// Everything a plot shows.
struct PlotContent
{
    std::vector<PlotSeries> series;
    std::vector<PlotMarker> markers;
    std::vector<PlotLine> lines;
    std::vector<PlotBand> bands;
    QStringList lanes; ///< a name per lane (at least one lane)
};

/// Curves over time in QPainter, drawn per pixel column: where several samples fall in one
/// column only their first, lowest, highest and last values are drawn (min/max
/// decimation), so a redraw costs about a few points per column and series, whatever the
/// number of samples. Lanes stack vertically, each with its own value range.
///
/// Mouse: the left button sets and drags the time cursor; the middle button (or Shift with
/// the left) pans both axes; the wheel zooms time about the mouse, Ctrl+wheel the values,
/// Alt+wheel scrolls the lanes.
/// Keys: A or Home frames all, F frames the focus range (the transitions).
class CurvePlot : public QWidget
{
    Q_OBJECT

public:
    explicit CurvePlot(QWidget *parent = nullptr);

    void setContent(PlotContent content);
    const PlotContent &content() const { return m_content; }

    /// The time range and the lanes' value ranges that hold everything.
    void frameAll();
    /// The time range [t0, t1] with the lanes' value ranges over it.
    void frameRange(float t0, float t1);
    /// The range frameSelection() (F) shows; frameAll() if empty.
    void setFocusRange(float t0, float t1);
    void frameSelection() { frameRange(m_focus0, m_focus1); }

    float timeBegin() const { return m_t0; }
    float timeEnd() const { return m_t1; }
    void setTimeRange(float t0, float t1);
    /// Pans by a fraction of the visible range (time) and of a lane's height (values).
    void pan(double dxFraction, double dyFraction);
    /// Zooms about time t (factor < 1 zooms in) and the values by `valueFactor`.
    void zoom(float t, double timeFactor, double valueFactor = 1);
    /// Scrolls the lanes (stacked, when they do not fit: each lane is at least 56 pixels
    /// high) by `pixels`, within their extent.
    void scrollLanes(int pixels);
    /// The value range a lane shows now.
    std::pair<float, float> laneRange(int lane) const;

    float cursorTime() const { return m_cursor; }
    void setCursorTime(float t);

    /// From how many points in view (about two per pixel column and curve at most) the
    /// curves are drawn by pixel columns instead of antialiased polylines.
    void setHeavyPoints(size_t points) { m_heavyPoints = points; }
    /// Draws into `target` of any paint device (the widget, an image for export).
    void render(QPainter &painter, const QRect &target);

    /// The time and value of a point of the widget in a lane (for tests).
    QPointF toScreen(int lane, float t, float y, const QRect &target) const;

Q_SIGNALS:
    /// The user moved the time cursor.
    void cursorMoved(float t);

protected:
    void paintEvent(QPaintEvent *) override;
    void mousePressEvent(QMouseEvent *e) override;
    void mouseMoveEvent(QMouseEvent *e) override;
    void mouseReleaseEvent(QMouseEvent *e) override;
    void wheelEvent(QWheelEvent *e) override;
    void keyPressEvent(QKeyEvent *e) override;

private:
    QRect plotArea(const QRect &target) const;
    QRect laneRect(int lane, const QRect &area) const;
    float timeAt(double x, const QRect &area) const;
    /// Appends the decimated polyline of `s` between time indices [lo, hi) to `out`.
    void decimate(const PlotSeries &s, const QRect &lane, float low, float high,
                  QPolygonF &out) const;
    /// Draws `s` into `columns`, the pixels of `image` column by column (the image's
    /// origin is the widget's `origin`), by pixel columns:
    /// per column the span from the lowest to the highest value in it, joined to the
    /// neighbouring columns. One pixel wide, no antialiasing: for heavy plots.
    void rasterize(const PlotSeries &s, const QRect &lane, float low, float high,
                   const QImage &image, std::vector<QRgb> &columns, QPoint origin) const;

    PlotContent m_content;
    std::vector<std::pair<float, float>> m_laneBase; ///< framed value range per lane
    double m_valueScale = 1, m_valueOffset = 0;      ///< zoom and pan of every lane's range
    float m_t0 = 0, m_t1 = 1;
    float m_focus0 = 0, m_focus1 = 0;
    int m_laneScroll = 0;
    size_t m_heavyPoints = 60000;
    float m_cursor = 0;
    bool m_scrubbing = false, m_panning = false;
    QPointF m_last;
    mutable QPolygonF m_buffer;
    QImage m_layer;              ///< the heavy plots' curves, drawn by rasterize()
    std::vector<QRgb> m_columns; ///< the same, column-major while they are drawn
};

} // namespace mpml3d::curves
