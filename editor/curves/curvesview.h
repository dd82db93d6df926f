#pragma once

#include "anim/transitionmetrics.h"
#include "editor/curves/curveplot.h"

#include <QPointer>
#include <QWidget>

#include <memory>

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QLineEdit;
class QTableWidget;
class QTreeWidget;
class QTreeWidgetItem;

namespace mpml3d::formats {
struct LoadedCharacter;
}
namespace mpml3d::player {
class Playback;
}
namespace mpml3d::studio {
class Workspace;
struct Selection;
} // namespace mpml3d::studio

namespace mpml3d::curves {

class TransitionCapture;

/// The transition curve plots (issue 20): a predecessor gesture with its adverbs cut at a
/// time into a successor (or rest), or a transition captured while the selected agent
/// played; for the joints selected in the tree, their channels over time under each
/// variant (thesis 5.2.3.4 and the two baselines, as they play), with the junctions, the
/// control points, d_i and d_max, the junction interval as a band and what leaves it
/// flagged; beside it the metrics per joint and variant. The time cursor poses the
/// character (poseAt) and the viewport's joint selection selects here (the workspace's).
class CurvesView : public QWidget
{
    Q_OBJECT

public:
    enum class Show { Quaternion, Euler, AngleFromRest, AngularSpeed, Translation, LinearSpeed };
    enum class Layout { Overlay, Normalised, Stacked };

    explicit CurvesView(studio::Workspace *workspace, QWidget *parent = nullptr);
    ~CurvesView() override;

    /// The character whose gestures are studied, as the agent `entity` has it.
    void setCharacter(const QString &entity,
                      std::shared_ptr<const formats::LoadedCharacter> character);
    const QString &entity() const { return m_entity; }

    /// The case: predecessor (by name), its adverbs ("a=v,..."), the cut, the successor
    /// (a name, or "rest").
    void setCase(const QString &from, const QString &adverbs, double cut, const QString &to);
    /// Shows the i-th kept transition of the agent (0: the oldest), false if none.
    bool showCaptured(int index);
    TransitionCapture *capture() const { return m_capture; }

    void setShow(Show show);
    void setPlotLayout(Layout layout);
    void setVariantShown(anim::TransitionVariant variant, bool shown);
    /// Selects joints in the tree (by name), replacing the selection.
    void selectJoints(const QStringList &names);
    QStringList selectedJoints() const;
    void setJointFilter(const QString &text);

    const anim::TransitionStudy *study() const { return m_study.get(); }
    const std::vector<anim::VariantSamples> &samples() const { return m_samples; }
    const std::vector<anim::ChannelMetrics> &metrics() const { return m_metrics; }
    CurvePlot *plot() const { return m_plot; }
    QTableWidget *table() const { return m_table; }
    QTreeWidget *jointTree() const { return m_tree; }

    /// Sorts the table by the worst overshoot first.
    void sortByWorst();
    /// What is shown as CSV ("variant,joint,quantity,t,value" rows) / as a PNG image.
    bool exportCsv(const QString &path, QString *error = nullptr) const;
    bool exportPng(const QString &path, QString *error = nullptr);

    /// Moves the time cursor (seconds from the cut) and poses the character there.
    void setTime(float t);

Q_SIGNALS:
    /// The character of `entity` at the cursor's moment of the first variant shown.
    void poseAt(const QString &entity, const anim::Pose &pose);

private:
    void fillGestures();
    void fillJoints();
    void fillCaptured();
    void rebuild();
    void replot();
    void fillTable();
    void selectionFromWorkspace(const studio::Selection &s);
    std::vector<anim::TransitionVariant> shownVariants() const;

    studio::Workspace *m_workspace;
    /// The playback m_capture observes: held apart from the workspace, which may be gone
    /// (or going) when this view is destroyed.
    QPointer<player::Playback> m_playback;
    TransitionCapture *m_capture;
    QString m_entity;
    std::shared_ptr<const formats::LoadedCharacter> m_character;
    std::unique_ptr<anim::TransitionStudy> m_study;
    std::vector<anim::VariantSamples> m_samples; ///< every variant, kAllVariants' order
    std::vector<anim::ChannelMetrics> m_metrics;
    int m_capturedShown = -1; ///< the kept transition shown, -1: the chosen case

    QComboBox *m_from, *m_to, *m_captured, *m_show, *m_layout;
    QLineEdit *m_adverbs, *m_search;
    QDoubleSpinBox *m_cut;
    std::vector<QCheckBox *> m_variants;
    QTreeWidget *m_tree;
    CurvePlot *m_plot;
    QTableWidget *m_table;
    bool m_syncing = false;
};

QColor variantColor(anim::TransitionVariant variant);

} // namespace mpml3d::curves
Q_DECLARE_METATYPE(mpml3d::anim::Pose)
