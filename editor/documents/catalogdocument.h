#pragma once

// A gestures file (thesis 6.2.4; runtime/formats/nativeformats.h) as a document: its text
// and a structured view of it kept in step both ways, with one undo history for both.

#include "documents/document.h"
#include "documents/textdocument.h"

#include "anim/catalog.h"
#include "anim/clip.h"
#include "formats/nativeformats.h"

#include <QFileSystemWatcher>
#include <QObject>
#include <QString>
#include <QStringList>

#include <map>
#include <memory>
#include <vector>

namespace mpml3d::studio {

struct TextEdit;
class CatalogCommand;
class MoveSampleCommand;

/// A gesture catalog being edited: the gestures file's text (textDocument(), what a text view
/// shows and edits) and the catalog it reads as (catalog(), what the adverb-space view shows).
///
/// The catalog document is a view-model over a text document: one it makes for itself, or
/// one it is given, such as the Document of the gestures file open in the IDE (document()),
/// which owns the file: saving, reloading, recovery and the check are that document's, and
/// the script editor shows the same text. Every change of the text (typing, undo and redo,
/// a reload from disk, a structured edit) reads the catalog again.
///
/// Every change is an undo command on undoStack(), the text document's: typing in the text
/// view and structured edits are undone in the order they were made. A structured edit
/// replaces only what it changes (an attribute value, an attribute, one element's line), so
/// the file written back is byte for byte the same elsewhere: comments, order, indentation
/// and quoting stay. After every change of the text the catalog is read again; when the text
/// does not read as a catalog, catalog() keeps the last one that did and error() says why.
///
/// Phases and their flags live in the samples' animation files (NAME.anim.xml): the document
/// holds the text of those given to setAnimationText() and edits their <Phase> elements the
/// same way, on the same undo stack.
///
/// Over a Document (the gestures file open in the IDE) the animation files come from disk:
/// each sample's file, named relative to the gestures file, is read when the catalog first
/// names it, and watched. The catalog document is then the Document's companion
/// (DocumentCompanion): the Document's save writes every modified animation file first
/// (atomically, only the edited attributes changed), its recovery entry keeps their unsaved
/// text, its reload reads them again. A file changed by another program is read again at
/// once when its text here is unmodified; when it is modified, the Document says
/// changedOnDisk() and the user's answer (reload, or keep: markUnsaved()) holds for it too;
/// unsaved edits of an animation file that did not change on disk survive a reload.
/// Every file written is told by animationSaved() (the workspace's resource cache forgets it).
/// After a save as, the animation files are those beside the new gestures file: read from
/// there where they are, else an edit of one is written there (or its save says why not).
///
/// Structured edits refuse (return false, push nothing, refusal() says why) an edit whose
/// result would not read back: a position with the wrong number of coordinates, outside the
/// adverb's range or on another sample, the last sample of a gesture, an empty name, and any
/// edit while the text does not read as a catalog or its Document is read-only (a file that
/// is not UTF-8 text). Indices are those of catalog().
class CatalogDocument : public QObject, public DocumentCompanion
{
    Q_OBJECT
public:
    /// A catalog document over a text document of its own (empty until load()).
    explicit CatalogDocument(QObject *parent = nullptr);
    /// The structured view of `text`, which it does not own and which must outlive it; the
    /// catalog is read from the text as it is now. When `text` is a Document, fileName()
    /// follows its path. Commands of this catalog document left on the text's undo stack
    /// refer to it: destroying it clears that stack when it holds one.
    explicit CatalogDocument(TextDocument *text, QObject *parent = nullptr);
    ~CatalogDocument() override;

    TextDocument *textDocument();
    const TextDocument *textDocument() const;
    /// The text document as the Document that owns the gestures file, or null when the text
    /// is not one (a text of its own, a plain TextDocument given).
    Document *document() const;
    QUndoStack *undoStack();
    const QString &text() const;

    /// Loads a gestures file's text (opening, reloading): no undo step, the history is
    /// cleared. `fileName` only names the file in error(). Over a Document, its load() and
    /// reload() read the file instead (the catalog follows them).
    void load(const QString &text, const QString &fileName = QString());
    /// The file error() names: the one given to load() or setFileName(), or the Document's
    /// path.
    QString fileName() const;
    /// Names the file in error() (and reads the text again under that name).
    void setFileName(const QString &fileName);

    /// The structured view: the catalog the text last read as (clips empty, sample clip -1).
    const anim::GestureCatalog &catalog() const;
    /// Whether the current text reads as a catalog.
    bool isValid() const;
    /// Why the current text does not read as a catalog (file, 1-based line and column,
    /// message); empty message when it does.
    const formats::FormatError &error() const;
    /// Why the last structured edit returned false.
    const QString &refusal() const;

    // --- Structured edits of the gestures file.
    /// Moves a sample to `position` (one coordinate per adverb). A drag sends every move with
    /// `commit` false and the last with `commit` true: the moves of one sample merge into one
    /// undo step until a committing one.
    bool moveSample(int gesture, int sample, const std::vector<float> &position,
                    bool commit = true);
    /// Makes the sample play `animation` (relative to the gestures file).
    bool setSampleAnimation(int gesture, int sample, const QString &animation);
    /// Adds a sample after the gesture's last one, on a line of its own indented like it.
    bool addSample(int gesture, const QString &animation, const std::vector<float> &position);
    /// Removes a sample (with its line, when it has the line to itself).
    bool removeSample(int gesture, int sample);
    bool renameAdverb(int gesture, int adverb, const QString &name);
    /// Sets an adverb's range; samples and the default must stay inside it.
    bool setAdverbRange(int gesture, int adverb, float min, float max);
    bool setAdverbDefault(int gesture, int adverb, float value);

    // --- The samples' animation files, for their phases.
    /// Gives the text of the animation file that samples name as `animation` (no undo step),
    /// as the text on disk. Replacing a text that differs from the one held clears the undo
    /// history when a command in it edits that file (it refers to the old text), as load()
    /// does.
    void setAnimationText(const QString &animation, const QString &text);
    /// The animation file's absolute path: `animation` relative to the gestures file's folder
    /// (fileName()); empty without a file name.
    QString animationPath(const QString &animation) const;
    /// Takes unsaved animation texts back from a recovery entry (Entry::files: absolute path
    /// to text) into the animation files read from disk, as unsaved edits (no undo step).
    /// Returns the paths it has no animation file for (their text is the caller's).
    QStringList restoreAnimationFiles(const QMap<QString, QString> &files);

    // --- DocumentCompanion: what the Document asks when it saves, recovers and reloads.
    bool hasUnsavedFiles() const override;
    bool saveFiles(QString *error) override;
    QMap<QString, QString> unsavedFiles() const override;
    void reloadFiles() override;
    void keepFiles() override;
    QStringList changedOnDiskFiles() const override;
    /// The animation files given, in name order.
    QStringList animations() const;
    /// The current text of an animation file given ("" for one not given).
    QString animationText(const QString &animation) const;
    /// The phases that animation file last read with; nullptr when it was not given (or
    /// never read).
    const std::vector<anim::Phase> *phases(const QString &animation) const;
    /// The animation as that file last read (duration, phases, keyframe tracks, not bound to
    /// a skeleton): what a save would write, unsaved edits included; null as phases() says.
    std::shared_ptr<const anim::Clip> clip(const QString &animation) const;
    /// The phases of a sample's animation file; nullptr as phases() says.
    const std::vector<anim::Phase> *samplePhases(int gesture, int sample) const;
    /// Whether the animation file's text differs from the one last given or marked saved:
    /// the animation files a save writes besides the gestures file.
    bool isAnimationModified(const QString &animation) const;
    /// The animation file's current text is what is on disk now.
    void setAnimationSaved(const QString &animation);
    /// Why the animation file's text does not read (empty message when it does).
    formats::FormatError animationError(const QString &animation) const;
    /// Sets name, begin, end and the flags of one phase, changing only the attributes that
    /// differ: a flag is written only when true, as the writer does, and removed when cleared.
    bool setPhase(const QString &animation, int phase, const anim::Phase &value);
    bool setPhaseFlags(const QString &animation, int phase, bool performing, bool vital,
                       bool vitalHold);

Q_SIGNALS:
    /// The sample's position changed (a structured edit, a text edit, undo or redo).
    void sampleMoved(int gesture, int sample);
    /// The sample's animation changed.
    void sampleChanged(int gesture, int sample);
    /// The adverb's name, range or default changed.
    void adverbChanged(int gesture, int adverb);
    /// The gesture's name, type or doc changed.
    void gestureChanged(int gesture);
    /// Gestures, samples or adverbs were added, removed or reordered, or the root changed:
    /// indices from before no longer hold. Sent instead of the finer signals.
    void structureChanged();
    /// After any change of catalog(), following the finer signals.
    void catalogChanged();
    /// The animation file's phases changed.
    void phasesChanged(const QString &animation);
    /// An animation file's text changed (what its save writes).
    void animationTextChanged(const QString &animation);
    /// isValid() or error() changed.
    void validityChanged(bool valid);
    /// An animation file was written (absolute path): whoever reads it reads it again.
    void animationSaved(const QString &path);

private:
    friend class CatalogCommand;
    struct Animation;
    struct Spans;

    /// Follows the text (and the Document's path) from now on.
    void attach();
    /// Applies (or, with `undo`, reverts) a command's edits, then reads the texts once.
    void applyEdits(const std::vector<TextEdit> &edits, bool undo);
    void textChanged();
    void reread();
    void rereadAnimation(const QString &name, Animation &animation);
    bool refuse(const QString &why);
    bool editable();
    bool checkGesture(int gesture);
    bool checkSample(int gesture, int sample);
    bool checkAdverb(int gesture, int adverb);
    /// Pushes `edits` as one command if the result reads back; else refuses with the reason.
    bool push(std::unique_ptr<CatalogCommand> command, const std::vector<TextEdit> &edits);
    bool resultReads(const std::vector<TextEdit> &edits);
    TextEdit setAttribute(int element, const QString &attribute, const QString &value);
    MoveSampleCommand *openDrag(int gesture, int sample);
    /// Over a Document with a file: reads the animation files the catalog names that are not
    /// held yet (catalogfiles.cpp).
    void loadAnimationFiles();
    /// The gestures file moved (save as): the animation files are those beside it now.
    void rebaseAnimationFiles();
    /// Replaces an animation file's text without an undo step; `saved` is the text on disk.
    void resetAnimation(const QString &name, Animation &animation, const QString &text,
                        const QString &saved);
    /// Reads an animation file from disk into `animation` (its bytes, whether it has a BOM).
    bool readAnimationFile(const QString &name, Animation &animation, QString *text);
    void animationFileChanged(const QString &path);
    void watchAnimations();

    std::unique_ptr<TextDocument> m_ownText; ///< the text when none was given
    TextDocument *m_text;                    ///< m_ownText's, or the one given
    QString m_fileName;
    anim::GestureCatalog m_catalog;
    formats::FormatError m_error;
    QString m_refusal;
    std::unique_ptr<Spans> m_spans;
    std::map<QString, std::unique_ptr<Animation>> m_animations;
    QFileSystemWatcher m_animationWatcher; ///< the animation files read from disk
    int m_applying = 0;
};

} // namespace mpml3d::studio
