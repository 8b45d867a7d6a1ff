-- tests/cli/ardour_load.lua - Ardour, headless (its Lua session tool, the
-- Dummy backend), loads the LV2 plugin on a stereo track and sets its
-- speed (tests/cli/hosts.sh, where Ardour is installed). Prints
-- "loaded" and "set" for the test to find. Argument: the session folder.
AudioEngine:set_backend("None (Dummy)", "", "")
local s = create_session(arg[1] or "session", "reparam", 48000)
assert(s, "no session")
local tl = s:new_audio_track(2, 2, nil, 1, "T", ARDOUR.PresentationInfo.max_order,
                             ARDOUR.TrackMode.Normal, true)
for t in tl:iter() do
  local p = ARDOUR.LuaAPI.new_plugin(s, "urn:reparam:live-stereo", ARDOUR.PluginType.LV2, "")
  if not p:isnil() then
    print("loaded")
    t:add_processor_by_index(p, 0, nil, true)
    if ARDOUR.LuaAPI.set_processor_param(p, 0, 0.8) then print("set") end
  end
end
close_session()
quit()
