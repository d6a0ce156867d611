/* evgrid/plugin.h — the plain C boundary between the evgrid host and a plugin shared library.
 *
 * Every plugin library exports exactly one symbol, EVGRID_PLUGIN_ENTRY_SYMBOL
 * ("evgrid_plugin_entry_v3": the name carries the API version), a function returning a pointer to
 * a static EvgridPluginDescriptor. The host recognises a plugin library by that entry point, not
 * by its file name: it reads the dynamic symbol table of every shared library (*.so) in a plugin
 * folder without loading it, loads those that export an "evgrid_plugin_entry_v<N>" symbol, and
 * names every other file it skipped and why (`evgrid plugins`). A library exporting the entry
 * point of another API version is reported as built for that version. The host then checks,
 * before it touches anything else:
 *   - api_version == EVGRID_PLUGIN_API_VERSION (the host refuses any other version), and
 *   - struct_size >= sizeof(EvgridPluginDescriptor) and param_spec_size ==
 *     sizeof(EvgridParamSpec) (a library built against another layout is refused).
 * Failures across this boundary are status codes plus a message buffer, never C++ exceptions.
 *
 * The instance that create() returns is a C++ object of the kind's SDK base class
 * (evgrid::Device, evgrid::Controller, ...; see evgrid/sdk.hpp). Plugins are therefore built with
 * the same compiler family and the same SDK headers as the host; EVGRID_PLUGIN_API_VERSION is
 * raised whenever any type in evgrid/sdk.hpp changes layout or meaning.
 *
 * Plugin authors do not write this by hand: the EVGRID_PLUGIN macro of evgrid/sdk.hpp does. */
#ifndef EVGRID_PLUGIN_H
#define EVGRID_PLUGIN_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Version of the plugin API described here and in evgrid/sdk.hpp. */
/* 2: PlannerInput::status, PlannerInput::events.
 * 3: device roles (descriptor device_role, DeviceDescription::role and ::plugin), optional device
 *    capabilities as opt-in interfaces (evgrid::IChannels, IPreview, ISessionLog), the entry
 *    symbol named after the version. */
#define EVGRID_PLUGIN_API_VERSION 3u
#define EVGRID_PLUGIN_ENTRY_FN evgrid_plugin_entry_v3
#define EVGRID_PLUGIN_STR2_(x) #x
#define EVGRID_PLUGIN_STR_(x) EVGRID_PLUGIN_STR2_(x)
#define EVGRID_PLUGIN_ENTRY_SYMBOL EVGRID_PLUGIN_STR_(EVGRID_PLUGIN_ENTRY_FN)
/* Every API version's entry symbol starts with this; the digits after it are the version. */
#define EVGRID_PLUGIN_ENTRY_PREFIX "evgrid_plugin_entry_v"

#if defined(__GNUC__)
#define EVGRID_EXPORT __attribute__((visibility("default")))
#else
#define EVGRID_EXPORT
#endif

typedef enum EvgridPluginKind {
  EVGRID_KIND_DEVICE = 1,
  EVGRID_KIND_FORECASTER = 2,
  EVGRID_KIND_CONTROLLER = 3,
  EVGRID_KIND_PLANNER = 4,
  EVGRID_KIND_ESTIMATOR = 5
} EvgridPluginKind;

/* What a device is (evgrid::DeviceRole in evgrid/types.hpp has the same values). Devices must
 * declare one; the other kinds have EVGRID_ROLE_NONE. */
typedef enum EvgridDeviceRole {
  EVGRID_ROLE_NONE = 0,
  EVGRID_ROLE_STORAGE = 1,
  EVGRID_ROLE_EV_CHARGING = 2,
  EVGRID_ROLE_GENERATION = 3,
  EVGRID_ROLE_LOAD = 4,
  EVGRID_ROLE_FLEXIBLE_LOAD = 5,
  EVGRID_ROLE_OTHER = 6
} EvgridDeviceRole;

typedef enum EvgridParamType {
  EVGRID_PARAM_DOUBLE = 1,       /* a number (TOML integer or float) */
  EVGRID_PARAM_INT = 2,          /* a TOML integer */
  EVGRID_PARAM_BOOL = 3,         /* true / false */
  EVGRID_PARAM_STRING = 4,       /* a string; `choices` may restrict it */
  EVGRID_PARAM_PATH = 5,         /* a file path, relative to the scenario file; must exist */
  EVGRID_PARAM_TRACE = 6,        /* the name of a [traces.NAME] table of the scenario */
  EVGRID_PARAM_DOUBLE_ARRAY = 7, /* an array of numbers; min/max bound every element */
  EVGRID_PARAM_STRING_ARRAY = 8, /* an array of strings */
  EVGRID_PARAM_TABLE_ARRAY = 9   /* an array of tables, each with the keys listed in `fields` */
} EvgridParamType;

/* One declared parameter of a plugin. */
typedef struct EvgridParamSpec {
  const char* name;          /* key in the scenario table, snake_case */
  uint32_t type;             /* EvgridParamType */
  const char* unit;          /* "kW", "kWh", "s", "1" (dimensionless), "" for none */
  const char* default_value; /* TOML literal ("0.5", "\"abc\"", "[1, 2]"); NULL: required */
  double min;                /* inclusive lower bound for numbers (-HUGE_VAL: none) */
  double max;                /* inclusive upper bound for numbers (+HUGE_VAL: none) */
  const char* choices;       /* strings: allowed values separated by '|', NULL for any */
  const char* doc;           /* one sentence */
  const struct EvgridParamSpec* fields; /* EVGRID_PARAM_TABLE_ARRAY: the keys of each table */
  uint32_t n_fields;
} EvgridParamSpec;

/* Status codes of create(). */
#define EVGRID_OK 0
#define EVGRID_ERR_PARAMS 1   /* the parameters are inconsistent: message says which */
#define EVGRID_ERR_FAILED 2   /* any other failure: message says what */

typedef struct EvgridPluginDescriptor {
  uint32_t api_version; /* EVGRID_PLUGIN_API_VERSION the plugin was built with */
  uint32_t struct_size; /* sizeof(EvgridPluginDescriptor) the plugin was built with */
  uint32_t kind;        /* EvgridPluginKind */
  const char* name;     /* unique per kind, snake_case: what a scenario's `plugin =` names */
  const char* version;  /* the plugin's own version, "MAJOR.MINOR.PATCH" */
  const char* summary;  /* one line */
  const EvgridParamSpec* params;
  uint32_t n_params;
  uint32_t param_spec_size; /* sizeof(EvgridParamSpec) the plugin was built with */
  /* Creates an instance from validated parameters. `params` points to the host's
   * evgrid::ParamSet. On success writes the instance (a pointer to the kind's SDK base class) to
   * *out and returns EVGRID_OK; otherwise writes a NUL-terminated message of at most errlen bytes
   * to err and returns an error code. */
  int (*create)(const void* params, void** out, char* err, size_t errlen);
  /* Destroys an instance made by create(). */
  void (*destroy)(void* instance);
  uint32_t device_role; /* EvgridDeviceRole: one of STORAGE..OTHER for devices, NONE otherwise */
} EvgridPluginDescriptor;

typedef const EvgridPluginDescriptor* (*EvgridPluginEntryFn)(void);

#ifdef __cplusplus
}
#endif

#endif /* EVGRID_PLUGIN_H */
