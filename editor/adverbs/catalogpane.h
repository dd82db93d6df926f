#pragma once

// The catalog pane: a gestures file (thesis 6.2.4) beside its text, as its gestures, the
// selected gesture's adverb space, its samples and their phases.

#include "editor/adverbs/bindings.h"

#include <QPointer>
#include <QWidget>

#include <vector>

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QFormLayout;
class QLabel;
class QListWidget;
class QPushButton;
class QSlider;
class QToolButton;
class QTableWidget;
class QTableWidgetItem;

namespace mpml3d::studio {
class CatalogDocument;
class Document;
class Workspace;
} // namespace mpml3d::studio

namespace mpml3d::editor {

class AdverbPlot;
class GesturePreview;
class PhaseTimeline;
class WeightBars;

/// The structured view of the front document when it is a gestures file: the list of its
/// gestures; the selected one's adverb space (AdverbPlot) with the axes to show and the
/// other adverbs pinned at the probe's values; the weights at the probe; its samples with
/// their coordinates to type, add (from an animation file), duplicate and remove; their
/// phases; and how well the other samples predict each one (leave one out).
///
/// Every edit goes through the catalog document over the file's Document
/// (Workspace::catalogOf), so it is a step of the one undo history that typing in the text
/// is on, and what the text says is what the pane shows. It reads the samples' animation
/// files for their phases (CatalogDocument::setAnimationText) when a gesture is chosen.
class CatalogPane : public QWidget
{
    Q_OBJECT

public:
    /// Follows the workspace's front document (null: only what setCatalog() gives).
    explicit CatalogPane(studio::Workspace *workspace = nullptr, QWidget *parent = nullptr);

    void setCatalog(studio::CatalogDocument *catalog);
    studio::CatalogDocument *catalog() const { return m_catalog; }
    /// The gesture shown, by index in the catalog (-1: none).
    void selectGesture(int gesture);
    int gesture() const;
    /// The sample selected (-1: none); shared with the workspace's selection.
    void selectSample(int sample);
    int selectedSample() const { return m_sample; }

    /// Types one coordinate of a sample (in the adverb's units): false with the reason in
    /// lastMessage() when the catalog refuses it (out of range, on another sample).
    bool setCoordinate(int sample, int adverb, double value);
    /// Adds a sample at the probe playing the animation file at `path`: a native
    /// .anim.xml file as it is, any other file through the importer (its first clip written
    /// as a .anim.xml beside the gestures file, in animations/ when there is one). The
    /// catalog names it relative to the gestures file.
    bool addSampleFrom(const QString &path);
    /// Adds a copy of a sample a grid step beside it (where there is room).
    bool duplicateSample(int sample);
    bool removeSample(int sample);
    /// Why the last edit was refused, or what the last one did.
    const QString &lastMessage() const { return m_message; }

    AdverbPlot *plot() const { return m_plot; }
    WeightBars *weightBars() const { return m_bars; }
    QListWidget *gestureList() const { return m_gestures; }
    QTableWidget *sampleTable() const { return m_samples; }
    QTableWidget *phaseTable() const { return m_phases; }
    /// The phases on one time axis (drag a boundary), and the selected phase's times and
    /// flags to type: each edit one step of the undo history.
    PhaseTimeline *phaseTimeline() const { return m_timeline; }
    QDoubleSpinBox *phaseBeginBox() const { return m_phaseBegin; }
    QDoubleSpinBox *phaseEndBox() const { return m_phaseEnd; }
    QCheckBox *performingBox() const { return m_performing; }
    QCheckBox *vitalBox() const { return m_vital; }
    QCheckBox *vitalHoldBox() const { return m_vitalHold; }
    QCheckBox *snapBox() const { return m_snap; }
    /// The leave-one-out view: for each sample, the weights the others get at its place.
    QTableWidget *leaveOneOutTable() const { return m_loo; }

    /// The AdverbBindings of the open scripts (and of the one playing) that drive the shown
    /// gesture's adverbs (bindingsOf()), in the order of the documents, and their table.
    const std::vector<GestureBinding> &bindings() const { return m_bindingList; }
    QTableWidget *bindingTable() const { return m_bindings; }
    /// While a presentation plays, the probe follows the adverbs the engine plays the shown
    /// gesture with on the selected agent (the workspace's selected entity; with none, the
    /// first agent that performs it): LiveAdverbs. Null without a workspace.
    LiveAdverbs *liveAdverbs() const { return m_live; }

    /// The shown gesture played on its character for the probe (the main window puts its
    /// scene in the viewport): looping, or held at the scrubber's time; it follows the probe
    /// and every edit. F5 on a gestures file starts it.
    GesturePreview *preview() const { return m_preview; }
    /// Starts the preview; false with why (lastMessage(), message()) when it cannot.
    bool startPreview();
    QToolButton *previewButton() const { return m_previewButton; }
    QCheckBox *loopBox() const { return m_loop; }
    /// 0 to 1000 over the blended gesture's duration: moving it holds the pose there.
    QSlider *scrubber() const { return m_scrub; }

Q_SIGNALS:
    /// A catalog is shown, or none is any more (for the dock to show or hide).
    void catalogShown(bool shown);
    /// Something to tell the user (a refused edit, an import's warnings).
    void message(const QString &text);

private:
    void showDocument(studio::Document *document);
    void refresh();
    void fillGestures();
    void fillAxes();
    void fillSamples();
    void fillPhases();
    void fillLeaveOneOut();
    void fillBindings();
    void fillPhaseEditor();
    void showPreviewTime();
    void phaseTimeTyped(bool end);
    void phaseFlagsTyped();
    void followLive();
    void showLive();
    void showWeights();
    void readAnimations();
    void sampleEdited(QTableWidgetItem *item);
    void chooseAnimation();
    bool say(const QString &text, bool ok);
    /// A free position for a new sample near `from`: itself if free, else a grid step away.
    bool freePosition(std::vector<float> &at) const;
    QString animationName(const QString &path, QString *error);

    QPointer<studio::Workspace> m_workspace;
    QPointer<studio::CatalogDocument> m_catalog;
    int m_sample = -1;
    bool m_filling = false;
    QString m_message;
    QLabel *m_banner;
    QListWidget *m_gestures;
    QComboBox *m_xAxis, *m_yAxis;
    QCheckBox *m_snap;
    QWidget *m_pinBox;
    QFormLayout *m_pins;
    std::vector<std::pair<int, QDoubleSpinBox *>> m_pinSpins;
    QLabel *m_probeLabel;
    AdverbPlot *m_plot;
    WeightBars *m_bars;
    QTableWidget *m_samples, *m_phases, *m_loo, *m_bindings;
    std::vector<GestureBinding> m_bindingList;
    LiveAdverbs *m_live = nullptr;
    QLabel *m_liveLabel;
    PhaseTimeline *m_timeline;
    GesturePreview *m_preview;
    QToolButton *m_previewButton;
    QCheckBox *m_loop;
    QSlider *m_scrub;
    QLabel *m_previewTime;
    QLabel *m_phaseLabel;
    QDoubleSpinBox *m_phaseBegin, *m_phaseEnd;
    QCheckBox *m_performing, *m_vital, *m_vitalHold;
    QPushButton *m_add, *m_duplicate, *m_remove;
};

} // namespace mpml3d::editor
