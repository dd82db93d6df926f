#pragma once

#include "viewport/overlays.h"

#include <QObject>

namespace mpml3d::viewport {

/// The agent and joint the user selected: shared by the viewport (which highlights it and
/// orbits around the agent), the state inspector and the curve plots.
class Selection : public QObject
{
    Q_OBJECT

public:
    using QObject::QObject;
    const JointRef &current() const { return m_current; }
    /// Selects a joint (or, with an empty joint name, an agent; an empty agent clears).
    void select(const JointRef &ref)
    {
        if (ref == m_current) return;
        m_current = ref;
        Q_EMIT changed(m_current);
    }
    void clear() { select({}); }

Q_SIGNALS:
    void changed(const mpml3d::viewport::JointRef &selection);

private:
    JointRef m_current;
};

} // namespace mpml3d::viewport
