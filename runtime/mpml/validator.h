#pragma once

#include "mpml/document.h"
#include "mpml/resources.h"

namespace mpml3d::plot {
class Plot;
}

namespace mpml3d {

namespace formats {
class ResourceCache;
}

struct ValidatorOptions
{
    /// Where character folders are looked up; null: no resource checks.
    const ResourceLocator *resources = nullptr;
    /// Where the characters' gesture catalogs come from (shared with the player and the
    /// views, reloaded when their files change); null: each check reads them itself.
    /// Validation reads a catalog's outline only (ResourceCache::catalog), never meshes or
    /// keyframes.
    formats::ResourceCache *cache = nullptr;
    /// At most this many diagnostics, the first by position, then one that says how many
    /// more there are (DiagnosticCollector).
    qsizetype maxDiagnostics = kDiagnosticLimit;
    /// Whether Validator::check builds CheckResult::plot; `mpml3d check` needs only the
    /// diagnostics, and the plot of a large script costs a quarter of its check's time.
    bool plot = true;
};

/// Parse and validate in one call: what `mpml3d check` and the editor run.
struct CheckResult
{
    std::shared_ptr<const Document> document;
    Diagnostics diagnostics;
    /// Those left out of `diagnostics` (the last of which then says how many there are).
    OmittedDiagnostics omitted;

    /// What the document's names resolve to, built by the validator as it resolves them:
    /// Validator::check (and so checkFile, checkText) sets it whenever it sets `document`
    /// (unless ValidatorOptions::plot is false),
    /// also for a document with errors (what does not resolve is absent from it; only the
    /// plot of a document without errors is fit to play).
    std::shared_ptr<const plot::Plot> plot;

    /// How many diagnostics of this severity the file has, those left out included.
    qsizetype count(Severity severity) const;
};

/// Checks a parsed document against the registry and the rules of the dialect: names,
/// references, commands and their arguments, perceptions, conditions, sync references
/// and start-link cycles. Returns diagnostics as values, sorted by position; the
/// document's own parse diagnostics are included. Nothing after validation fails on a
/// document without errors. At most ValidatorOptions::maxDiagnostics are returned, then
/// one (kMoreDiagnosticsCode) that says how many more there are, as severe as the worst
/// of them; `omitted`, when given, receives their counts. Runs on the calling thread.
class Validator
{
public:
    explicit Validator(const lang::Registry &registry = lang::Registry::builtin());

    Diagnostics validate(const Document &document, const ValidatorOptions &options = {},
                         OmittedDiagnostics *omitted = nullptr) const;
    /// Validates and resolves: the diagnostics and the plot (CheckResult::plot).
    CheckResult check(std::shared_ptr<const Document> document,
                      const ValidatorOptions &options = {}) const;

private:
    const lang::Registry &m_registry;
};

CheckResult checkFile(const QString &path, const ResourceLocator *resources = nullptr,
                      formats::ResourceCache *cache = nullptr);
CheckResult checkText(const QString &text, const QString &fileName,
                      const ResourceLocator *resources = nullptr,
                      formats::ResourceCache *cache = nullptr);

} // namespace mpml3d
