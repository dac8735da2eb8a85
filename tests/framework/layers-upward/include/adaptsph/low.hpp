#pragma once
// A lower layer.
