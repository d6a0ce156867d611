/* A plugin built for another plugin API version (its entry point says so): the host must refuse it. */
#include <evgrid/plugin.h>

static int create(const void* params, void** out, char* err, size_t errlen) {
  (void)params; (void)out; (void)err; (void)errlen;
  return EVGRID_ERR_FAILED;
}
static void destroy(void* p) { (void)p; }

static const EvgridPluginDescriptor d = {
    999u, sizeof(EvgridPluginDescriptor), EVGRID_KIND_CONTROLLER, "future_controller", "9.0.0",
    "Built for plugin API 999", 0, 0, sizeof(EvgridParamSpec), create, destroy, EVGRID_ROLE_NONE};

EVGRID_EXPORT const EvgridPluginDescriptor* evgrid_plugin_entry_v999(void) { return &d; }
