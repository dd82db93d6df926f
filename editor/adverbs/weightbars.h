#pragma once

#include <QStringList>
#include <QWidget>

#include <vector>

namespace mpml3d::editor {

/// One bar per sample: its colour, its name and its weight (0 to 1) as a bar and a
/// percentage. What the adverb-space pane shows of the weights at the probe.
class WeightBars : public QWidget
{
    Q_OBJECT

public:
    explicit WeightBars(QWidget *parent = nullptr);
    /// The samples' names and weights (one per name; missing ones count as 0).
    void setWeights(const QStringList &labels, const std::vector<float> &weights);
    const std::vector<float> &weights() const { return m_weights; }
    const QStringList &labels() const { return m_labels; }

    QSize sizeHint() const override;
    QSize minimumSizeHint() const override;

protected:
    void paintEvent(QPaintEvent *event) override;

private:
    int rowHeight() const;

    QStringList m_labels;
    std::vector<float> m_weights;
};

} // namespace mpml3d::editor
