#pragma once

#include <QList>
#include <QStringView>

#include <utility>

namespace mpml3d::speech {

/// The words of an utterance, as the subactions of a speech action are counted:
/// maximal runs of non-space characters holding at least one letter or digit.
/// Returns [begin, end) index pairs into `text`.
QList<std::pair<qsizetype, qsizetype>> utteranceWords(QStringView text);
qsizetype utteranceWordCount(QStringView text); ///< utteranceWords(text).size(), without a list

} // namespace mpml3d::speech
