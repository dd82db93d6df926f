#pragma once

// The phases of one gesture's samples side by side on one time axis (thesis 5.1.2, eq. 5.2:
// the samples are aligned by their phase boundaries), to drag and type.

#include "anim/clip.h"

#include <QPointer>
#include <QWidget>

#include <vector>

namespace mpml3d::studio {
class CatalogDocument;
}

namespace mpml3d::editor {

/// One row per sample of the gesture shown: its animation's phases as bars from their begin
/// to their end on a time axis shared by all rows (seconds from the clip's start), named, a
/// vital phase hatched and marked V (a vital hold VH), the performing phase under a band.
/// Thin lines join the same keytime (0, every phase boundary, the duration) of neighbouring
/// rows: the points the engine aligns the samples at (eq. 5.2). A last row shows the
/// keytimes blended with the weights at the probe (setWeights()), as the engine blends them
/// (anim::GestureState): what a performance at the probe takes.
///
/// A phase boundary (a begin or an end) is dragged with the mouse: it moves, in steps of a
/// millisecond, between its neighbours on its row and inside the clip; where two phases
/// meet, both move. The edit goes through the catalog document (setPhase) at the release,
/// one undo step; while it is dragged, only the row shows where it goes. A click on a bar
/// selects that phase (phaseSelected(): the pane types its times and flags).
class PhaseTimeline : public QWidget
{
    Q_OBJECT

public:
    explicit PhaseTimeline(QWidget *parent = nullptr);

    void setCatalog(studio::CatalogDocument *catalog);
    void setGesture(int gesture);
    int gesture() const { return m_gesture; }
    /// The samples' weights at the probe (one per sample; others: no blended row).
    void setWeights(const std::vector<float> &weights);

    int sampleCount() const { return int(m_rows.size()); }
    /// The phases of a sample's animation as the catalog document reads them (empty when
    /// its file was not read).
    const std::vector<anim::Phase> &phases(int sample) const;
    float duration(int sample) const;
    /// The keytimes blended with the weights (eq. 5.2), empty when the samples do not align
    /// or no weights were given.
    const std::vector<float> &blendedKeytimes() const { return m_blended; }

    /// The phase selected (-1: none).
    void selectPhase(int sample, int phase);
    int selectedSample() const { return m_selSample; }
    int selectedPhase() const { return m_selPhase; }

    /// The time axis: the x of a time in seconds, and back (clamped to the axis).
    double xOf(double seconds) const;
    double timeAt(double x) const;
    /// Where a sample's row is drawn (the blended row for sampleCount()).
    QRectF rowRect(int sample) const;
    /// Where a phase boundary is drawn, to drag it: the begin or the end of a phase.
    QPointF boundaryPoint(int sample, int phase, bool end) const;

    /// Moves a phase's begin or end (of the sample's animation file) to `seconds`, the
    /// neighbouring phase's end or begin with it where the two meet: one undo step. False
    /// with why in refusal() when `seconds` is not between the boundary's neighbours on the
    /// row (or inside the clip), or the catalog document refuses.
    bool moveBoundary(int sample, int phase, bool end, float seconds);
    const QString &refusal() const { return m_refusal; }
    /// The range a boundary may move in (its neighbours on the row, the clip's ends).
    std::pair<float, float> boundaryRange(int sample, int phase, bool end) const;

    QSize sizeHint() const override;
    QSize minimumSizeHint() const override;

Q_SIGNALS:
    void phaseSelected(int sample, int phase);
    /// A refused edit, to tell the user.
    void message(const QString &text);

protected:
    void paintEvent(QPaintEvent *event) override;
    void mousePressEvent(QMouseEvent *event) override;
    void mouseMoveEvent(QMouseEvent *event) override;
    void mouseReleaseEvent(QMouseEvent *event) override;

private:
    struct Row
    {
        QString animation;
        QString label;
        float duration = 0;
        std::vector<anim::Phase> phases;
        bool read = false;
    };
    void reread();
    void blend();
    int rowAt(double y) const;
    /// The phase whose begin (end false) or end is within reach of `pos`, on its row.
    bool boundaryAt(QPointF pos, int &sample, int &phase, bool &end) const;
    /// The phase that meets `phase` at that boundary, -1 if none.
    int adjacent(const Row &row, int phase, bool end) const;
    double axisEnd() const;
    QRectF axisRect() const;
    int labelWidth() const;

    QPointer<studio::CatalogDocument> m_catalog;
    int m_gesture = -1;
    std::vector<Row> m_rows;
    std::vector<QString> m_phaseNames; ///< in first-seen order: a colour each
    std::vector<float> m_weights;
    std::vector<float> m_blended;
    int m_selSample = -1, m_selPhase = -1;
    struct Drag
    {
        int sample = -1, phase = -1;
        bool end = false;
        float time = 0;
        bool moved = false;
    } m_drag;
    QString m_refusal;
};

} // namespace mpml3d::editor
