"""The settings of a sweep: a grid {pointer: [values]} (their product) or a list of settings."""
import copy
import itertools
import json
import math


class GridError(ValueError):
    """A grid that cannot be swept; the message names the entry and the fix."""


class SettingError(ValueError):
    """A setting's pointer the scene has no place for; the message names it."""


def _check_pointer(pointer, where):
    if not isinstance(pointer, str) or not pointer.startswith("/"):
        raise GridError(f"{where}: {pointer!r} is not a JSON pointer: write the field's path, e.g. \"/objects/1/mass_kg\"")


def _check_value(value, where):
    # the value goes to Scene.set as JSON: NaN or infinity has no JSON form, and a set or an object
    # of another kind would be refused far from here, on a worker
    try:
        json.dumps(value, allow_nan=False)
    except (TypeError, ValueError):
        raise GridError(f"{where}: {value!r} is not a JSON value: give a number, string, bool, list or dict") from None


def expand_grid(grid):
    """[{pointer: value}] in sweep order. A dict's product has its first pointer varying slowest (as
    itertools.product does), so a row's index and its setting never depend on how it was run."""
    if isinstance(grid, dict):
        if not grid:
            raise GridError("grid: no pointer: give at least one, e.g. {\"/objects/1/mass_kg\": [0.05, 0.1]}")
        lists = []
        for pointer, values in grid.items():
            _check_pointer(pointer, "grid")
            if isinstance(values, (str, bytes, dict)) or not hasattr(values, "__iter__"):
                raise GridError(f"grid[{pointer!r}]: {values!r} is not a list of values: write [value, ...]")
            values = [v.item() if hasattr(v, "item") else v for v in values]  # numpy scalars as Python numbers
            if not values:
                raise GridError(f"grid[{pointer!r}]: an empty list: give at least one value")
            for v in values:
                _check_value(v, f"grid[{pointer!r}]")
            lists.append(values)
        keys = list(grid)
        return [dict(zip(keys, combo)) for combo in itertools.product(*lists)]
    if isinstance(grid, (list, tuple)):
        settings = []
        for k, setting in enumerate(grid):
            if not isinstance(setting, dict):
                raise GridError(f"grid[{k}]: {setting!r} is not a setting: write {{\"/pointer\": value, ...}}")
            clean = {}
            for pointer, value in setting.items():
                _check_pointer(pointer, f"grid[{k}]")
                value = value.item() if hasattr(value, "item") else value
                _check_value(value, f"grid[{k}][{pointer!r}]")
                clean[pointer] = value
            settings.append(clean)
        if not settings:
            raise GridError("grid: an empty list: give at least one setting")
        return settings
    raise GridError(f"grid: {type(grid).__name__} is neither {{pointer: [values]}} nor [{{pointer: value}}, ...]")


def pointer_columns(settings):
    """The pointers of every setting, in the order they first appear."""
    seen = {}
    for s in settings:
        for p in s:
            seen.setdefault(p, None)
    return list(seen)


def is_number(v):
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)


def _tokens(pointer):
    return [t.replace("~1", "/").replace("~0", "~") for t in pointer.split("/")[1:]]


def apply_setting(doc, setting, where="<scene dict>"):
    """`doc` (a scene dict, changed in place) with each pointer of `setting` set, as Scene.set sets it: the
    parent must exist (a misspelt "/objets/0/mass_kg" makes no new branch), a list is indexed by a number
    below its length or "-" (append). The whole setting is applied before the scene loader reads the
    result once: no order of a setting's fields passes through a scene it would refuse (mu_s lowered below
    mu_d before mu_d is). Raises SettingError naming the pointer."""
    for pointer, value in setting.items():
        tokens = _tokens(pointer)
        if not tokens:
            raise SettingError(f"{where}: \"\" is the whole scene: set a field of it, e.g. /objects/1/mass_kg")
        parent = doc
        for k, t in enumerate(tokens[:-1]):
            parent = _child(parent, t, pointer, "/" + "/".join(tokens[:k + 1]), where)
        last = tokens[-1]
        if isinstance(parent, list):
            if last == "-":
                parent.append(copy.deepcopy(value))
            else:
                parent[_index(parent, last, pointer, where)] = copy.deepcopy(value)
        elif isinstance(parent, dict):
            parent[last] = copy.deepcopy(value)
        else:
            raise SettingError(f"{where}: {pointer}: its parent is a {type(parent).__name__}, which has no fields")
    return doc


def _index(items, token, pointer, where):
    if not token.isdigit():
        raise SettingError(f"{where}: {pointer}: {token!r} indexes a list: index it by a number")
    i = int(token)
    if i >= len(items):
        raise SettingError(f"{where}: {pointer}: the list has {len(items)} items (0 to {len(items) - 1}; \"-\" appends one)")
    return i


def _child(node, token, pointer, upto, where):
    if isinstance(node, list):
        return node[_index(node, token, pointer, where)]
    if isinstance(node, dict) and token in node:
        return node[token]
    raise SettingError(f"{where}: {pointer}: the scene has no {upto}: change a field of something the scene has")
