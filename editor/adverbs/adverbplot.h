#pragma once

// The plot of one gesture's adverb space (thesis 5.1.2): its samples as labelled points to
// drag, the probe (the adverb setting to blend for) and the field of the samples' regions.

#include "editor/adverbs/adverbspace.h"

#include <QImage>
#include <QPointer>
#include <QWidget>

#include <vector>

namespace mpml3d::studio {
class CatalogDocument;
}

namespace mpml3d::editor {

/// A gesture's adverb space drawn over two of its adverbs (the x and y axes, named with their
/// ranges), or over one as a line, with each sample's weight as a curve over it. Samples are
/// labelled points in their colours; the probe is a ring. The field behind them shows which
/// sample dominates where (AdverbSpace's regionField); with more than two adverbs it is the
/// slice through the probe: the other adverbs are pinned at the probe's values.
///
/// Dragging a sample moves it through the catalog document (CatalogDocument::moveSample,
/// commit false while it moves and true at the release: one undo step per drag), clamped to
/// the adverbs' ranges and, with snap() on, to a grid of gridSteps() per range. A press
/// anywhere else places the probe there and drags it. Hovering shows the weights at the
/// pointer (hoverWeights(), and a tooltip). The plot shows what the catalog reads as: every
/// edit, from here or from the text, arrives through the document's signals.
///
/// While a sample is dragged, the field is computed coarser (one weight per block of pixels)
/// when the full one took longer than a frame at 60 Hz; it is computed in full again when
/// the drag ends.
class AdverbPlot : public QWidget
{
    Q_OBJECT

public:
    explicit AdverbPlot(QWidget *parent = nullptr);

    /// The catalog shown (null: none) and which of its gestures.
    void setCatalog(studio::CatalogDocument *catalog);
    studio::CatalogDocument *catalog() const { return m_catalog; }
    void setGesture(int gesture);
    int gesture() const { return m_gesture; }
    /// The gesture as last read (empty one when there is none).
    const AdverbSpace &space() const { return m_space; }

    /// The adverbs on the axes; y -1 shows the space as a line over x. Out-of-range or equal
    /// axes fall back to the first two adverbs.
    void setAxes(int x, int y);
    int xAxis() const { return m_x; }
    int yAxis() const { return m_y; }

    /// The probe: one value per adverb in the adverbs' units, inside their ranges (clamped);
    /// the gesture's defaults when it is chosen.
    const std::vector<float> &probe() const { return m_probe; }
    void setProbe(const std::vector<float> &probe);
    /// The samples' weights at the probe (the engine's).
    std::vector<float> probeWeights() const;

    void setSnap(bool on);
    bool snap() const { return m_snap; }
    static constexpr int gridSteps() { return 10; }

    /// The sample marked as selected (-1: none); selecting does not emit sampleClicked().
    void setSelectedSample(int sample);
    int selectedSample() const { return m_selected; }

    /// The rectangle the axes span, in widget coordinates.
    QRect plotRect() const;
    /// Where a sample is drawn (its coordinates on the axes; in a line, at the top of its
    /// weight curve).
    QPointF samplePoint(int sample) const;
    QPointF probePoint() const;
    /// The adverb values shown at a widget position: the axes' values there (clamped to the
    /// ranges), the others the probe's.
    std::vector<float> valuesAt(QPointF pos) const;
    /// The weights at the point last hovered (empty when the pointer is not over the plot).
    const std::vector<float> &hoverWeights() const { return m_hover; }
    /// The adverb values of the point hoverWeights() are for.
    const std::vector<float> &hoverValues() const { return m_hoverAt; }
    /// The field as last drawn and whether it was the coarse one of a drag.
    const QImage &field() const { return m_field; }
    bool fieldIsCoarse() const { return m_fieldStep > 1; }

    QSize sizeHint() const override { return {340, 300}; }
    QSize minimumSizeHint() const override { return {200, 160}; }

Q_SIGNALS:
    void probeChanged();
    /// The user pressed on a sample.
    void sampleClicked(int sample);
    void hoverChanged();

protected:
    void paintEvent(QPaintEvent *event) override;
    void mousePressEvent(QMouseEvent *event) override;
    void mouseMoveEvent(QMouseEvent *event) override;
    void mouseReleaseEvent(QMouseEvent *event) override;
    void leaveEvent(QEvent *event) override;
    void resizeEvent(QResizeEvent *event) override;

private:
    void reread();
    void invalidateField() { m_fieldDirty = true; }
    void updateField();
    int sampleAt(QPointF pos) const;
    /// A value of an adverb from a fraction of its range, clamped and snapped as a drag is.
    float valueOf(int adverb, double fraction) const;
    double fractionOf(int adverb, float value) const;
    void paintAxes(class QPainter &p, QRect r);
    void paintCurves(class QPainter &p, QRect r);
    void paintSamples(class QPainter &p, QRect r);
    QString sampleLabel(int sample) const;

    QPointer<studio::CatalogDocument> m_catalog;
    int m_gesture = -1;
    AdverbSpace m_space;
    std::vector<std::vector<float>> m_positions; ///< in the adverbs' units, per sample
    std::vector<QString> m_labels;
    int m_x = 0, m_y = 1;
    std::vector<float> m_probe;
    bool m_snap = false;
    int m_selected = -1;
    enum class Drag { None, Sample, Probe } m_drag = Drag::None;
    int m_dragSample = -1;
    bool m_dragMoved = false;
    QPointF m_dragOffset;
    std::vector<float> m_hover;
    std::vector<float> m_hoverAt;
    QImage m_field;
    bool m_fieldDirty = true;
    int m_fieldStep = 1;
    double m_fullFieldMs = 0; ///< how long the last full field took
};

} // namespace mpml3d::editor
