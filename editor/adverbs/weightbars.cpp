#include "editor/adverbs/weightbars.h"

#include "editor/adverbs/adverbspace.h"

#include <QPainter>

#include <algorithm>

namespace mpml3d::editor {

WeightBars::WeightBars(QWidget *parent) : QWidget(parent)
{
    setSizePolicy(QSizePolicy::Preferred, QSizePolicy::Fixed);
}

void WeightBars::setWeights(const QStringList &labels, const std::vector<float> &weights)
{
    const bool resized = labels.size() != m_labels.size();
    m_labels = labels;
    m_weights = weights;
    m_weights.resize(size_t(labels.size()), 0.0f);
    if (resized) updateGeometry();
    update();
}

int WeightBars::rowHeight() const
{
    return fontMetrics().height() + 4;
}

QSize WeightBars::sizeHint() const
{
    return {320, std::max<int>(1, int(m_labels.size())) * rowHeight() + 4};
}

QSize WeightBars::minimumSizeHint() const
{
    return {160, sizeHint().height()};
}

void WeightBars::paintEvent(QPaintEvent *)
{
    QPainter p(this);
    const QFontMetrics fm = fontMetrics();
    int labelWidth = 0;
    for (const QString &l : m_labels)
        labelWidth = std::max(labelWidth, fm.horizontalAdvance(l));
    labelWidth = std::min(labelWidth + 4, width() / 2);
    const int percentWidth = fm.horizontalAdvance(QStringLiteral("100.0 %")) + 6;
    const int h = rowHeight();
    const auto colours = sampleColours();
    for (int i = 0; i < int(m_labels.size()); ++i) {
        const int y = 2 + i * h;
        const QColor c = QColor::fromRgb(colours[size_t(i) % colours.size()]);
        p.fillRect(QRect(2, y + 3, h - 6, h - 6), c);
        p.setPen(palette().color(QPalette::WindowText));
        const QRect label(h, y, labelWidth, h);
        p.drawText(label, Qt::AlignVCenter | Qt::AlignLeft,
                   fm.elidedText(m_labels[i], Qt::ElideMiddle, labelWidth));
        const int x0 = label.right() + 8, x1 = width() - percentWidth - 4;
        const float w = std::clamp(m_weights[size_t(i)], 0.0f, 1.0f);
        p.fillRect(QRect(x0, y + 3, std::max(0, x1 - x0), h - 6), palette().color(QPalette::Base));
        p.fillRect(QRect(x0, y + 3, int(float(std::max(0, x1 - x0)) * w), h - 6), c);
        p.drawText(QRect(x1 + 4, y, percentWidth, h), Qt::AlignVCenter | Qt::AlignRight,
                   QStringLiteral("%1 %").arg(100.0 * double(m_weights[size_t(i)]), 0, 'f', 1));
    }
}

} // namespace mpml3d::editor
