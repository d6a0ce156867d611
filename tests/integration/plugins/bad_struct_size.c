/* A plugin whose descriptor has another layout (a smaller struct): the host must refuse it. */
#include <evgrid/plugin.h>

static int create(const void* params, void** out, char* err, size_t errlen) {
  (void)params; (void)out; (void)err; (void)errlen;
  return EVGRID_ERR_FAILED;
}
static void destroy(void* p) { (void)p; }

static const EvgridPluginDescriptor d = {
    EVGRID_PLUGIN_API_VERSION, 16u, EVGRID_KIND_CONTROLLER, "old_layout", "1.0.0",
    "Descriptor of another layout", 0, 0, sizeof(EvgridParamSpec), create, destroy, EVGRID_ROLE_NONE};

EVGRID_EXPORT const EvgridPluginDescriptor* evgrid_plugin_entry_v3(void) { return &d; }
