#pragma once
// Groups and sync-groups (Musialski et al. 2012, Sections 4 and 4.2).
//
// A group is an ordered set of shapes anywhere in the document. A sync-group additionally
// promises: its members were leaves when it was built (so no pixel is covered twice) and all
// members have the same topology; synchronized edits act on corresponding shapes of every member.

#include "model/shape.h"

#include <string>
#include <vector>

namespace fenestra {

struct Group {
    GroupId id = kNoGroup;
    std::string name;
    std::vector<NodeId> members;
    bool sync = false;

    bool contains(NodeId n) const {
        for (NodeId m : members)
            if (m == n) return true;
        return false;
    }
    friend bool operator==(const Group&, const Group&) = default;
};

}  // namespace fenestra
